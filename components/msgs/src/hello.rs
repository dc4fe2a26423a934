//! The start-up handshake of an external node: one [`Hello`] on the
//! `hello` channel, saying who it is (role, pid) and exactly what it will
//! read and write (type name, size, alignment and layout hash of each), so
//! the scheduler can refuse a mismatched mirror by name before any tick.

use crate::layout::WireLayout;
use bytemuck::{Pod, Zeroable};
use iceoryx2::prelude::ZeroCopySend;

/// `Hello::magic`: the bytes "FPHELLO1" read as a little-endian u64.
pub const HELLO_MAGIC: u64 = u64::from_le_bytes(*b"FPHELLO1");

/// `Hello::contract_version`: bumped whenever the wire contract changes;
/// every message's type name ends in `::v` and this number.
pub const CONTRACT_VERSION: u32 = 4;

/// Bytes of a type name in a [`Hello`] (NUL-padded UTF-8).
pub const TYPE_NAME_BYTES: usize = 64;

/// Values of [`Hello::role`].
pub mod role {
    /// The estimator: reads `sensors`, writes `estimate`.
    pub const ESTIMATOR: u32 = 1;
    /// The controller: reads `estimate`, writes `command`.
    pub const CONTROLLER: u32 = 2;

    /// The role's name ("estimator", "controller"), or None.
    pub fn name(code: u32) -> Option<&'static str> {
        match code {
            ESTIMATOR => Some("estimator"),
            CONTROLLER => Some("controller"),
            _ => None,
        }
    }
}

/// Values of [`Hello::command_mode`] and [`crate::HelloReply::command_mode`]:
/// what an external controller commands (`--external-command`).
pub mod command_mode {
    /// Not a controller (the estimator's Hello).
    pub const NONE: u32 = 0;
    /// A body torque (`Command.torque_b_nm`); with reaction wheels finepoint
    /// allocates it to the flight model's wheel set.
    pub const BODY_TORQUE: u32 = 1;
    /// Wheel motor torques and a magnetorquer dipole
    /// (`Command.wheel_torque_nm`, `dipole_b_am2`), applied as given.
    pub const WHEELS: u32 = 2;

    /// The mode's name as `--external-command` spells it, or None.
    pub fn name(code: u32) -> Option<&'static str> {
        match code {
            NONE => Some("none"),
            BODY_TORQUE => Some("body_torque"),
            WHEELS => Some("wheels"),
            _ => None,
        }
    }
}

/// An external node's announcement (external node → scheduler), sent once.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, Pod, Zeroable)]
#[type_name("finepoint::Hello::v4")]
pub struct Hello {
    /// [`HELLO_MAGIC`].
    pub magic: u64,
    /// [`CONTRACT_VERSION`] the node was written against.
    pub contract_version: u32,
    /// One of [`role`].
    pub role: u32,
    /// The node's process id (reported as `processes.<role>` and watched).
    pub pid: u32,
    /// One of [`command_mode`]: what a controller commands (0 for the estimator).
    pub command_mode: u32,
    /// Type name of the message it reads, NUL-padded.
    pub input_type_name: [u8; TYPE_NAME_BYTES],
    /// Size of the message it reads, bytes.
    pub input_size: u64,
    /// Alignment of the message it reads, bytes.
    pub input_alignment: u64,
    /// Layout hash of the message it reads.
    pub input_layout_hash: u64,
    /// Type name of the message it writes, NUL-padded.
    pub output_type_name: [u8; TYPE_NAME_BYTES],
    /// Size of the message it writes, bytes.
    pub output_size: u64,
    /// Alignment of the message it writes, bytes.
    pub output_alignment: u64,
    /// Layout hash of the message it writes.
    pub output_layout_hash: u64,
    /// Monotonic clock at publish, ns (timing only).
    pub publish_mono_ns: u64,
}

/// What a node says it reads or writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TypeOffer {
    /// Type name.
    pub type_name: String,
    /// Size, bytes.
    pub size: u64,
    /// Alignment, bytes.
    pub alignment: u64,
    /// Layout hash.
    pub layout_hash: u64,
}

impl TypeOffer {
    /// The offer of the Rust type `T` itself (what the scheduler expects).
    pub fn of<T: WireLayout>() -> Self {
        Self { type_name: T::TYPE_NAME.into(), size: T::SIZE as u64, alignment: T::ALIGN as u64, layout_hash: T::LAYOUT_HASH }
    }
}

impl std::fmt::Display for TypeOffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} bytes, alignment {}, layout {:#018x})", self.type_name, self.size, self.alignment, self.layout_hash)
    }
}

/// `s` as NUL-padded UTF-8 in `N` bytes, cut at a character boundary.
pub(crate) fn text_bytes<const N: usize>(s: &str) -> [u8; N] {
    let mut out = [0u8; N];
    let mut n = s.len().min(N);
    while !s.is_char_boundary(n) {
        n -= 1;
    }
    out[..n].copy_from_slice(&s.as_bytes()[..n]);
    out
}

/// The text of NUL-padded UTF-8 bytes (up to the first NUL).
pub(crate) fn text_str(b: &[u8]) -> String {
    let end = b.iter().position(|c| *c == 0).unwrap_or(b.len());
    String::from_utf8_lossy(&b[..end]).into_owned()
}

fn name_bytes(s: &str) -> [u8; TYPE_NAME_BYTES] {
    text_bytes(s)
}

fn name_str(b: &[u8; TYPE_NAME_BYTES]) -> String {
    text_str(b)
}

impl Hello {
    /// The Hello of a node of `role` in process `pid` reading `I` and
    /// writing `O`, commanding as `command_mode` says (0 for the estimator).
    pub fn new<I: WireLayout, O: WireLayout>(role: u32, pid: u32, command_mode: u32) -> Self {
        Self {
            magic: HELLO_MAGIC,
            contract_version: CONTRACT_VERSION,
            role,
            pid,
            command_mode,
            input_type_name: name_bytes(I::TYPE_NAME),
            input_size: I::SIZE as u64,
            input_alignment: I::ALIGN as u64,
            input_layout_hash: I::LAYOUT_HASH,
            output_type_name: name_bytes(O::TYPE_NAME),
            output_size: O::SIZE as u64,
            output_alignment: O::ALIGN as u64,
            output_layout_hash: O::LAYOUT_HASH,
            publish_mono_ns: 0,
        }
    }

    /// What the node says it reads.
    pub fn input(&self) -> TypeOffer {
        TypeOffer {
            type_name: name_str(&self.input_type_name),
            size: self.input_size,
            alignment: self.input_alignment,
            layout_hash: self.input_layout_hash,
        }
    }

    /// What the node says it writes.
    pub fn output(&self) -> TypeOffer {
        TypeOffer {
            type_name: name_str(&self.output_type_name),
            size: self.output_size,
            alignment: self.output_alignment,
            layout_hash: self.output_layout_hash,
        }
    }
}

impl Default for Hello {
    fn default() -> Self {
        Zeroable::zeroed()
    }
}
