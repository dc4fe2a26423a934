//! A message's fields as typed values, in file order: what the CSV export
//! (`log --csv`) and the MCAP export (`log --mcap`, `run --mcap`) both
//! write, so the two agree value for value.

use super::format::Applied;
use finepoint_msgs::{Command, Deterministic, Estimate, FieldKind, FieldSpec, SensorSample};

/// One element of a message field, as its wire type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldValue {
    /// An unsigned 64-bit integer (ticks, times, counters).
    U64(u64),
    /// An unsigned 32-bit integer (flags, codes, counts).
    U32(u32),
    /// A float.
    F64(f64),
}

/// As the CSV export writes it (Rust's shortest round-trip form).
impl std::fmt::Display for FieldValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FieldValue::U64(v) => write!(f, "{v}"),
            FieldValue::U32(v) => write!(f, "{v}"),
            FieldValue::F64(v) => write!(f, "{v}"),
        }
    }
}

/// Every deterministic field of `m` in wire order: its spec and its
/// elements (one for a scalar, `count` for an array). The CSV export and
/// the MCAP export both read messages through this.
pub fn field_values<T: Deterministic>(m: &T) -> Vec<(&'static FieldSpec, Vec<FieldValue>)> {
    let mut b = Vec::new();
    m.write_deterministic(&mut b);
    let mut out = Vec::with_capacity(T::FIELDS.len());
    let mut off = 0;
    for f in T::FIELDS {
        let mut elems = Vec::with_capacity(f.count);
        for _ in 0..f.count {
            let s = &b[off..off + f.kind.size()];
            elems.push(match f.kind {
                FieldKind::U64 => FieldValue::U64(u64::from_le_bytes(s.try_into().expect("8"))),
                FieldKind::U32 => FieldValue::U32(u32::from_le_bytes(s.try_into().expect("4"))),
                FieldKind::F64 => FieldValue::F64(f64::from_le_bytes(s.try_into().expect("8"))),
            });
            off += f.kind.size();
        }
        out.push((f, elems));
    }
    out
}

/// A wire message as exported: its deterministic fields, then its timing
/// stamps (never part of a digest), named and in this order.
pub trait Exported: Deterministic {
    /// The timing stamps' names, ns.
    const TIMING: &'static [&'static str];
    /// Their values, in the order of [`Exported::TIMING`].
    fn timing(&self) -> Vec<u64>;
}

impl Exported for SensorSample {
    const TIMING: &'static [&'static str] = &["publish_mono_ns"];
    fn timing(&self) -> Vec<u64> {
        vec![self.publish_mono_ns]
    }
}

impl Exported for Estimate {
    const TIMING: &'static [&'static str] = &["compute_ns", "received_mono_ns", "publish_mono_ns"];
    fn timing(&self) -> Vec<u64> {
        vec![self.compute_ns, self.received_mono_ns, self.publish_mono_ns]
    }
}

impl Exported for Command {
    const TIMING: &'static [&'static str] = &["solve_ns", "compute_ns", "received_mono_ns", "publish_mono_ns"];
    fn timing(&self) -> Vec<u64> {
        vec![self.solve_ns, self.compute_ns, self.received_mono_ns, self.publish_mono_ns]
    }
}

/// The columns of applied.csv for tick `tick`, by name (the MCAP export's
/// applied message has the same names and values).
pub fn applied_columns(tick: u64, a: &Applied) -> [(&'static str, FieldValue); 7] {
    use FieldValue::{F64, U32, U64};
    [
        ("tick", U64(tick)),
        ("torque_x_nm", F64(a.torque_b_nm[0])),
        ("torque_y_nm", F64(a.torque_b_nm[1])),
        ("torque_z_nm", F64(a.torque_b_nm[2])),
        ("command_missed", U32(a.flags & 1)),
        ("estimate_missing", U32((a.flags >> 1) & 1)),
        ("switch_steps", U32(a.switch_steps)),
    ]
}
