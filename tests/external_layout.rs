//! The layout guard at connection: a Hello whose messages differ from the
//! contract in type name, size, alignment or layout hash is refused with a
//! message naming the channel and each difference; and a service whose
//! payload type differs (iceoryx2's `IncompatibleTypes`) is reported with
//! the channel and the expected and offered type name, size and alignment.

use finepoint_msgs::{command_mode, role, Command, Estimate, Hello, SensorSample, WireLayout, CONTRACT_VERSION};
use finepoint_runtime::process::{prefix_files, unique_prefix, PrefixGuard, RoleContract};
use finepoint_runtime::transport::ipc::{IpcNode, WaitStrategy};

/// A correct Hello of `role` (a controller commanding a body torque).
fn good(role: &str) -> Hello {
    RoleContract::of(role).unwrap().hello(4242, command_mode::BODY_TORQUE)
}

/// The check of a run whose `--external-command` is body torque.
fn check_hello(h: &Hello) -> Result<&'static str, (Option<&'static str>, String)> {
    finepoint_runtime::process::check_hello(h, command_mode::BODY_TORQUE)
}

#[test]
fn a_correct_hello_is_accepted_for_each_role() {
    assert_eq!(check_hello(&good("controller")), Ok("controller"));
    assert_eq!(check_hello(&good("estimator")), Ok("estimator"));
    // What each role reads and writes, by the contract's table.
    let h = good("estimator");
    assert_eq!(h.input().type_name, SensorSample::TYPE_NAME);
    assert_eq!(h.output().type_name, Estimate::TYPE_NAME);
    assert_eq!(h.pid, 4242);
}

#[test]
fn a_reordered_command_of_equal_size_is_refused_naming_the_channel() {
    let mut h = good("controller");
    h.output_layout_hash ^= 1; // what a swapped pair of u32 fields does (see wire_contract.rs)
    let (role, msg) = check_hello(&h).unwrap_err();
    assert_eq!(role, Some("controller"));
    assert!(msg.starts_with("channel `command`"), "{msg}");
    assert!(msg.contains("layout hash"), "{msg}");
    assert!(!msg.contains("size "), "only the hash differs: {msg}");
    assert!(!msg.contains("channel `estimate`"), "the input is fine: {msg}");
}

#[test]
fn every_difference_is_named() {
    let mut h = good("controller");
    h.input_size = Estimate::SIZE as u64 - 8;
    h.input_alignment = 4;
    h.output_type_name = [0; finepoint_msgs::TYPE_NAME_BYTES];
    h.output_type_name[..11].copy_from_slice(b"my::Command");
    let (_, msg) = check_hello(&h).unwrap_err();
    assert!(msg.contains(&format!("channel `estimate`: offered {}", Estimate::TYPE_NAME)), "{msg}");
    assert!(msg.contains(&format!("size {} bytes (expected {})", Estimate::SIZE - 8, Estimate::SIZE)), "{msg}");
    assert!(msg.contains("alignment 4 (expected 8)"), "{msg}");
    assert!(msg.contains("channel `command`: offered my::Command"), "{msg}");
    assert!(msg.contains(&format!("type name \"my::Command\" (expected \"{}\")", Command::TYPE_NAME)), "{msg}");
}

#[test]
fn a_controller_commanding_otherwise_than_the_run_is_refused_naming_both() {
    let mut h = good("controller");
    h.command_mode = command_mode::WHEELS;
    let (role, msg) = check_hello(&h).unwrap_err();
    assert_eq!(role, Some("controller"));
    assert!(msg.contains("command_mode 2 (wheels)"), "{msg}");
    assert!(msg.contains("`--external-command` is body_torque"), "{msg}");
    // The same Hello is right for a run that expects wheel torques.
    assert_eq!(finepoint_runtime::process::check_hello(&h, command_mode::WHEELS), Ok("controller"));
    // The estimator commands nothing: its Hello says 0 whatever the run's mode.
    let est = good("estimator");
    assert_eq!(est.command_mode, command_mode::NONE);
    assert_eq!(finepoint_runtime::process::check_hello(&est, command_mode::WHEELS), Ok("estimator"));
    let mut est = est;
    est.command_mode = command_mode::BODY_TORQUE;
    assert!(check_hello(&est).unwrap_err().1.contains("an estimator's Hello says 0"));
}

#[test]
fn a_foreign_or_future_hello_is_refused() {
    let mut h = good("controller");
    h.magic = 0;
    assert!(check_hello(&h).unwrap_err().1.contains("magic"));
    let mut h = good("controller");
    h.role = 7;
    assert!(check_hello(&h).unwrap_err().1.contains("role 7"));
    let mut h = good("estimator");
    h.contract_version = CONTRACT_VERSION + 1;
    let (r, m) = check_hello(&h).unwrap_err();
    assert_eq!(r, Some("estimator"));
    assert!(m.contains("wire-contract version"), "{m}");
    assert_eq!(role::name(role::CONTROLLER), Some("controller"));
}

#[test]
fn incompatible_service_types_are_named_with_both_sides() {
    let guard = PrefixGuard::new(unique_prefix());
    let prefix = guard.prefix().to_string();
    {
        // Someone created `command` carrying Estimates; finepoint opens it for Commands.
        let other = IpcNode::new(&prefix, "other").unwrap();
        let _wrong = other.publisher::<Estimate>("command").unwrap();
        let node = IpcNode::new(&prefix, "scheduler").unwrap();
        let err = node.subscriber::<Command>("command", WaitStrategy::Block).err().expect("refused").to_string();
        assert!(err.contains("channel `command`"), "{err}");
        assert!(
            err.contains(&format!("finepoint expects {} ({} bytes, alignment 8)", Command::TYPE_NAME, Command::SIZE)),
            "{err}"
        );
        assert!(
            err.contains(&format!("the service carries {} ({} bytes, alignment 8)", Estimate::TYPE_NAME, Estimate::SIZE)),
            "{err}"
        );
    }
    drop(guard);
    assert!(prefix_files(&prefix).is_empty());
}
