//! Field-level comparison of two messages: the first deterministic field
//! that differs, with its old and new values.

use finepoint_msgs::{Deterministic, FieldKind};

/// The first difference found.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// Tick.
    pub tick: u64,
    /// Channel name.
    pub channel: &'static str,
    /// Field (with element index for arrays).
    pub field: String,
    /// Recorded value.
    pub old: String,
    /// Re-computed value.
    pub new: String,
}

fn element(bytes: &[u8], kind: FieldKind) -> String {
    match kind {
        FieldKind::U64 => u64::from_le_bytes(bytes.try_into().expect("8 bytes")).to_string(),
        FieldKind::U32 => u32::from_le_bytes(bytes.try_into().expect("4 bytes")).to_string(),
        FieldKind::F64 => format!("{:e}", f64::from_le_bytes(bytes.try_into().expect("8 bytes"))),
    }
}

/// Compare `old` with `new` field by field (bit for bit).
pub fn first_difference<T: Deterministic>(tick: u64, channel: &'static str, old: &T, new: &T) -> Option<Difference> {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    old.write_deterministic(&mut a);
    new.write_deterministic(&mut b);
    if a == b {
        return None;
    }
    let mut off = 0;
    for f in T::FIELDS {
        let size = f.kind.size();
        for i in 0..f.count {
            let (x, y) = (&a[off..off + size], &b[off..off + size]);
            if x != y {
                let field = if f.count == 1 { f.name.to_string() } else { format!("{}[{i}]", f.name) };
                return Some(Difference { tick, channel, field, old: element(x, f.kind), new: element(y, f.kind) });
            }
            off += size;
        }
    }
    Some(Difference {
        tick,
        channel,
        field: "(encoding)".into(),
        old: format!("{} bytes", a.len()),
        new: format!("{} bytes", b.len()),
    })
}

/// The largest difference of one kind found over a whole replay.
#[derive(Debug, Clone, PartialEq)]
pub struct Extreme {
    /// The size of the difference (absolute, or relative to the recorded value).
    pub size: f64,
    /// Tick.
    pub tick: u64,
    /// Channel name.
    pub channel: &'static str,
    /// Field (with element index).
    pub field: String,
    /// Recorded value.
    pub old: f64,
    /// Re-computed value.
    pub new: f64,
}

/// Every difference of a replay, counted: how many field elements differ on
/// how many ticks, and the largest absolute and relative difference of the
/// floating-point fields. Fed one message pair at a time, in tick order;
/// constant memory.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiffSummary {
    /// The first difference.
    pub first: Option<Difference>,
    /// Field elements that differ, over every message compared.
    pub fields: u64,
    /// Integer fields among them (counters, flags, status codes: never noise).
    pub integer_fields: u64,
    /// Ticks with at least one difference.
    pub ticks: u64,
    /// Message pairs compared.
    pub compared: u64,
    /// The largest absolute difference of a floating-point field.
    pub max_abs: Option<Extreme>,
    /// The largest relative difference |new − old| / |old| (recorded value ≠ 0).
    pub max_rel: Option<Extreme>,
    last_tick: Option<u64>,
}

impl DiffSummary {
    /// Whether nothing differed.
    pub fn identical(&self) -> bool {
        self.first.is_none()
    }

    /// Compare one message pair of `tick` and count what differs.
    pub fn add<T: Deterministic>(&mut self, tick: u64, channel: &'static str, old: &T, new: &T) {
        self.compared += 1;
        let Some(first) = first_difference(tick, channel, old, new) else { return };
        if self.first.is_none() {
            self.first = Some(first);
        }
        if self.last_tick != Some(tick) {
            self.ticks += 1;
            self.last_tick = Some(tick);
        }
        let (mut a, mut b) = (Vec::new(), Vec::new());
        old.write_deterministic(&mut a);
        new.write_deterministic(&mut b);
        let mut off = 0;
        for f in T::FIELDS {
            let size = f.kind.size();
            for i in 0..f.count {
                let (x, y) = (&a[off..off + size], &b[off..off + size]);
                off += size;
                if x == y {
                    continue;
                }
                self.fields += 1;
                if f.kind != FieldKind::F64 {
                    self.integer_fields += 1;
                    continue;
                }
                let (o, n) =
                    (f64::from_le_bytes(x.try_into().expect("8 bytes")), f64::from_le_bytes(y.try_into().expect("8 bytes")));
                let field = || if f.count == 1 { f.name.to_string() } else { format!("{}[{i}]", f.name) };
                let abs = (n - o).abs();
                let extreme = |size| Extreme { size, tick, channel, field: field(), old: o, new: n };
                if abs.is_finite() && self.max_abs.as_ref().is_none_or(|m| abs > m.size) {
                    self.max_abs = Some(extreme(abs));
                }
                let rel = abs / o.abs();
                if o != 0.0 && rel.is_finite() && self.max_rel.as_ref().is_none_or(|m| rel > m.size) {
                    self.max_rel = Some(extreme(rel));
                }
            }
        }
    }

    /// Whether the differences look like a floating-point change (a
    /// compiler, CPU or libm that rounds differently) rather than a change of
    /// behaviour: only floating-point fields differ, every one by a relative
    /// 1e-9 or less.
    pub fn looks_like_rounding(&self) -> bool {
        self.integer_fields == 0 && self.max_rel.as_ref().is_some_and(|m| m.size <= 1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use finepoint_msgs::Command;

    fn command(tick: u64, torque: [f64; 3], status: u32) -> Command {
        let mut c = Command { tick, status, ..Command::default() };
        c.torque_b_nm = torque;
        c
    }

    #[test]
    fn the_summary_counts_every_difference_and_keeps_the_largest() {
        let mut s = DiffSummary::default();
        let base = [1e-4, -2e-4, 0.0];
        s.add(0, "command", &command(0, base, 0), &command(0, base, 0));
        assert!(s.identical());
        // Tick 1: one field off by 1e-12 relative; tick 2: one field 1.5× (relative 0.5,
        // absolute 1e-4), one from 0 to 1e-3 (the largest absolute, no relative).
        s.add(1, "command", &command(1, base, 0), &command(1, [1e-4 * (1.0 + 1e-12), -2e-4, 0.0], 0));
        s.add(2, "command", &command(2, base, 0), &command(2, [1e-4, -2e-4 * 1.5, 1e-3], 0));
        assert_eq!((s.ticks, s.fields, s.compared, s.integer_fields), (2, 3, 3, 0));
        assert_eq!(s.first.as_ref().map(|d| (d.tick, d.field.as_str())), Some((1, "torque_b_nm[0]")));
        let abs = s.max_abs.as_ref().unwrap();
        assert_eq!((abs.tick, abs.field.as_str()), (2, "torque_b_nm[2]"));
        assert!((abs.size - 1e-3).abs() < 1e-15);
        let rel = s.max_rel.as_ref().unwrap();
        assert_eq!((rel.tick, rel.field.as_str()), (2, "torque_b_nm[1]"));
        assert!((rel.size - 0.5).abs() < 1e-12);
        assert!(!s.looks_like_rounding());
        // A status code that differs is behaviour, whatever the floats say.
        let mut r = DiffSummary::default();
        r.add(3, "command", &command(3, base, 0), &command(3, [1e-4 * (1.0 + 1e-13), -2e-4, 0.0], 0));
        assert!(r.looks_like_rounding());
        r.add(4, "command", &command(4, base, 0), &command(4, base, 2));
        assert!(!r.looks_like_rounding());
        assert_eq!(r.integer_fields, 1);
    }
}
