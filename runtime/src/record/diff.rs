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
