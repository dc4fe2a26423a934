//! docs/wire-contract.md cannot drift from the code: its tables (services
//! and their iceoryx2 settings, every message's type name, size, alignment,
//! layout hash and fields) are regenerated here from the Rust types —
//! `offset_of!`, `size_of`, `align_of`, the transport's constants — and the
//! test fails when the document differs. `FINEPOINT_BLESS=1 cargo test
//! --release --test wire_contract` rewrites the generated sections.
//!
//! Independently of the tables, the layout facts are checked against the
//! compiler: the fields tile each struct with no gap (so no padding hides
//! between them), the type names are the ones iceoryx2 registers, and a
//! reordering of two same-size fields changes the layout hash.

use finepoint_msgs::{
    command_mode, layout_hash, rejected, role, Command, Estimate, Hello, HelloReply, SensorSample, WireField, WireLayout,
    CONTRACT_VERSION, HELLO_MAGIC, REPLY_MAGIC,
};
use finepoint_runtime::nodes::STOP_TICK;
use finepoint_runtime::process::RoleContract;
use finepoint_runtime::transport::ipc::{channel, event_settings, EVENT_ID, PUBSUB_QOS, SERVICE_ROOT};
use std::path::Path;

mod generated_doc;

fn doc_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/wire-contract.md")
}

/// Who publishes and who subscribes on each channel: the external roles'
/// contracts plus the scheduler's own ports (runtime/src/scheduler/ipc.rs).
fn services_table() -> String {
    let est = RoleContract::of("estimator").unwrap();
    let ctl = RoleContract::of("controller").unwrap();
    let rows: [(&str, String, &str, &str); 5] = [
        (channel::SENSORS, est.input.type_name.clone(), "scheduler", "estimator"),
        (
            channel::ESTIMATE,
            est.output.type_name.clone(),
            "estimator; the scheduler (the stop message only)",
            "controller, scheduler",
        ),
        (channel::COMMAND, ctl.output.type_name.clone(), "controller", "scheduler"),
        (channel::HELLO, Hello::TYPE_NAME.to_string(), "each external node", "scheduler"),
        (channel::HELLO_REPLY, HelloReply::TYPE_NAME.to_string(), "scheduler", "each external node"),
    ];
    assert_eq!(est.input_channel, channel::SENSORS);
    assert_eq!(ctl.input_channel, channel::ESTIMATE);
    assert_eq!(ctl.output_channel, channel::COMMAND);
    let q = PUBSUB_QOS;
    let mut s = String::from("| channel | service name | payload type_name | publisher | subscribers |\n|---|---|---|---|---|\n");
    for (c, ty, p, subs) in rows {
        s += &format!("| `{c}` | `{SERVICE_ROOT}{c}` | `{ty}` | {p} | {subs} |\n");
    }
    let e = event_settings();
    s += &format!(
        "\nEvery pub/sub service is created with: `history_size` = {}, `subscriber_max_buffer_size` = {}, \
`max_subscribers` = {}, `max_publishers` = {}; finepoint's own subscribers ask for a buffer of {}. \
These are upper bounds: an opener may ask for less (or nothing), never more.\n\n\
Every event service (same name as its pub/sub service) has iceoryx2's defaults: `max_listeners` = {}, \
`max_notifiers` = {}, `event_id_max_value` = {}. Each publisher notifies event id {EVENT_ID} after every sample.\n",
        q.history_size,
        q.subscriber_max_buffer_size,
        q.max_subscribers,
        q.max_publishers,
        q.subscriber_buffer_size,
        e.max_listeners,
        e.max_notifiers,
        e.event_id_max_value
    );
    s
}

fn message_table<T: WireLayout>() -> String {
    let mut s = format!(
        "`type_name` = `{}`, size {} bytes, alignment {}, layout hash `{:#018x}`\n\n\
| offset | field | C type | count | bytes | unit | meaning |\n|---:|---|---|---:|---:|---|---|\n",
        T::TYPE_NAME,
        T::SIZE,
        T::ALIGN,
        T::LAYOUT_HASH
    );
    for f in T::WIRE_FIELDS {
        s += &format!(
            "| {} | `{}` | `{}` | {} | {} | {} | {} |\n",
            f.offset,
            f.name,
            f.ty.c_name(),
            f.count,
            f.size(),
            f.unit,
            f.meaning
        );
    }
    s
}

fn constants_table() -> String {
    format!(
        "| name | value |\n|---|---|\n\
| stop tick | `{STOP_TICK}` (u64::MAX) |\n\
| `Hello.magic` | `{HELLO_MAGIC:#018x}` (\"FPHELLO1\", little-endian) |\n\
| `HelloReply.magic` | `{REPLY_MAGIC:#018x}` (\"FPREPLY1\", little-endian) |\n\
| `contract_version` (Hello, HelloReply; every type name ends in `::v{CONTRACT_VERSION}`) | {CONTRACT_VERSION} |\n\
| `Hello.role` | {} = estimator, {} = controller |\n\
| `command_mode` | {} = none (the estimator), {} = body torque, {} = wheels |\n\
| `Estimate.rejected` bits | {} = telescope sample gated out, {} = star-tracker sample gated out, {} = telescope sample gated but fused by the lock-out recovery, {} = star-tracker sample likewise |\n\
| layout-hash type codes | uint8_t = 1, uint32_t = 2, uint64_t = 3, double = 4 (the only element types a finepoint message uses) |\n",
        role::ESTIMATOR,
        role::CONTROLLER,
        command_mode::NONE,
        command_mode::BODY_TORQUE,
        command_mode::WHEELS,
        rejected::TELESCOPE,
        rejected::STAR_TRACKER,
        rejected::TELESCOPE_RECOVERED,
        rejected::STAR_TRACKER_RECOVERED,
    )
}

/// The generated sections, by marker name.
fn sections() -> Vec<(&'static str, String)> {
    vec![
        ("services", services_table()),
        ("SensorSample", message_table::<SensorSample>()),
        ("Estimate", message_table::<Estimate>()),
        ("Command", message_table::<Command>()),
        ("Hello", message_table::<Hello>()),
        ("HelloReply", message_table::<HelloReply>()),
        ("constants", constants_table()),
    ]
}

#[test]
fn the_document_matches_the_types() {
    generated_doc::check_page(&doc_path(), &sections(), "wire_contract");
}

#[test]
fn the_readme_links_the_document() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    assert!(readme.contains("(docs/wire-contract.md)"), "README.md must link docs/wire-contract.md");
}

/// The fields tile the struct: each starts where the last ended, the last
/// ends at `size_of`, and the sizes add up — so there is no padding.
fn assert_tiles<T: WireLayout>() {
    let mut end = 0;
    for f in T::WIRE_FIELDS {
        assert_eq!(f.offset, end, "{}: field `{}` starts at {}, the previous ended at {end}", T::TYPE_NAME, f.name, f.offset);
        assert_eq!(f.offset % f.ty.size(), 0, "{}: `{}` is misaligned", T::TYPE_NAME, f.name);
        end = f.offset + f.size();
    }
    assert_eq!(end, std::mem::size_of::<T>(), "{}: the fields do not cover the struct", T::TYPE_NAME);
    assert_eq!(T::ALIGN, 8, "{}: every message is 8-byte aligned (u64/f64 fields)", T::TYPE_NAME);
}

#[test]
fn fields_tile_every_message_without_padding() {
    assert_tiles::<SensorSample>();
    assert_tiles::<Estimate>();
    assert_tiles::<Command>();
    assert_tiles::<Hello>();
    assert_tiles::<HelloReply>();
}

#[test]
fn type_names_are_the_ones_iceoryx2_registers() {
    // The `#[type_name]` strings the messages' ZeroCopySend derive declares,
    // as the record log and iceoryx2 see them, spelled out here independently.
    assert_eq!(SensorSample::TYPE_NAME, "finepoint::SensorSample::v4");
    assert_eq!(Estimate::TYPE_NAME, "finepoint::Estimate::v4");
    assert_eq!(Command::TYPE_NAME, "finepoint::Command::v4");
    assert_eq!(Hello::TYPE_NAME, "finepoint::Hello::v4");
    assert_eq!(HelloReply::TYPE_NAME, "finepoint::HelloReply::v4");
    // Every type name carries the contract version.
    let suffix = format!("::v{CONTRACT_VERSION}");
    for name in [SensorSample::TYPE_NAME, Estimate::TYPE_NAME, Command::TYPE_NAME, Hello::TYPE_NAME, HelloReply::TYPE_NAME] {
        assert!(name.ends_with(&suffix), "{name} does not end in {suffix}");
    }
    let msgs = Path::new(env!("CARGO_MANIFEST_DIR")).join("components/msgs/src");
    let files = [
        ("sensor_sample.rs", SensorSample::TYPE_NAME),
        ("estimate.rs", Estimate::TYPE_NAME),
        ("command.rs", Command::TYPE_NAME),
        ("hello.rs", Hello::TYPE_NAME),
        ("hello_reply.rs", HelloReply::TYPE_NAME),
    ];
    for (file, name) in files {
        let src = std::fs::read_to_string(msgs.join(file)).unwrap();
        assert!(src.contains(&format!("#[type_name(\"{name}\")]")), "{file} declares #[type_name(\"{name}\")]");
    }
}

/// FNV-1a 64 written out byte by byte, as the document describes it.
fn reference_hash(type_name: &str, size: u64, align: u64, fields: &[(&str, u64, u8, u64)]) -> u64 {
    let mut bytes: Vec<u8> = type_name.bytes().chain([0]).chain(size.to_le_bytes()).chain(align.to_le_bytes()).collect();
    for (name, offset, code, count) in fields {
        bytes.extend(name.bytes().chain([0]).chain(offset.to_le_bytes()).chain([*code]).chain(count.to_le_bytes()));
    }
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn the_layout_hash_is_the_documented_fnv1a() {
    // Command written out by hand from the C layout (not from the table).
    let fields = [
        ("tick", 0, 3, 1),
        ("t_ns", 8, 3, 1),
        ("torque_b_nm", 16, 4, 3),
        ("iterations", 40, 2, 1),
        ("status", 44, 2, 1),
        ("fallback", 48, 2, 1),
        ("reserved", 52, 2, 1),
        ("wheel_torque_nm", 56, 4, 4),
        ("dipole_b_am2", 88, 4, 3),
        ("solve_ns", 112, 3, 1),
        ("compute_ns", 120, 3, 1),
        ("received_mono_ns", 128, 3, 1),
        ("publish_mono_ns", 136, 3, 1),
    ];
    assert_eq!(Command::LAYOUT_HASH, reference_hash("finepoint::Command::v4", 144, 8, &fields));
    // FNV-1a of the empty input is the offset basis; of "a", the published value.
    assert_eq!(reference_hash("", 0, 0, &[]), layout_hash("", 0, 0, &[]));
    assert_eq!(
        [b'a'].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0100_0000_01b3)),
        0xaf63_dc4c_8601_ec8c
    );
}

#[test]
fn a_reordered_struct_of_equal_size_hashes_differently() {
    // Swap `iterations` and `status` (both u32): same size, same type name.
    let mut swapped: Vec<WireField> = Command::WIRE_FIELDS.to_vec();
    swapped.swap(3, 4);
    (swapped[3].offset, swapped[4].offset) = (swapped[4].offset, swapped[3].offset);
    let h = layout_hash(Command::TYPE_NAME, Command::SIZE, Command::ALIGN, &swapped);
    assert_ne!(h, Command::LAYOUT_HASH);
    // Retyping a field (u32 → a 4-byte type of another code) changes it too.
    let mut retyped: Vec<WireField> = Command::WIRE_FIELDS.to_vec();
    retyped[3].ty = finepoint_msgs::WireType::U8;
    retyped[3].count = 4;
    assert_ne!(layout_hash(Command::TYPE_NAME, Command::SIZE, Command::ALIGN, &retyped), Command::LAYOUT_HASH);
}
