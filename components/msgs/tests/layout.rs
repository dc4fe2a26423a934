//! The wire contract: field tables describe the deterministic encoding
//! exactly (sizes add up, each field decodes back to the struct's value),
//! and the structs have no padding (bytemuck::Pod) and stable sizes.

use finepoint_msgs::{Command, Deterministic, Estimate, FieldKind, SensorSample};

fn encoded_len<T: Deterministic>() -> usize {
    T::FIELDS.iter().map(|f| f.kind.size() * f.count).sum()
}

fn roundtrip<T: Deterministic>(msg: &T) -> Vec<u8> {
    let mut b = Vec::new();
    msg.write_deterministic(&mut b);
    assert_eq!(b.len(), encoded_len::<T>());
    b
}

#[test]
fn field_tables_match_the_encoding() {
    let s = SensorSample { tick: 3, gyro_rad_s: [1.0, 2.0, 3.0], telescope_valid: 1, ..Default::default() };
    let b = roundtrip(&s);
    // telescope_valid sits after tick, t_ns, gyro (3), quaternion (4), LOS (2).
    let off = 8 + 8 + 24 + 32 + 16;
    assert_eq!(u32::from_le_bytes(b[off..off + 4].try_into().unwrap()), 1);
    roundtrip(&Estimate::default());
    let c = Command { torque_b_nm: [0.0, -2.5, 0.0], status: 4, ..Default::default() };
    let b = roundtrip(&c);
    assert_eq!(f64::from_le_bytes(b[24..32].try_into().unwrap()), -2.5);
    assert_eq!(Command::FIELDS.iter().filter(|f| f.kind == FieldKind::U32).count(), 3);
}

#[test]
fn sizes_are_stable() {
    // Changing these changes the log format: bump its version.
    // SensorSample: tick, t_ns, gyro 3, quaternion 4, LOS 2, two u32 flags,
    // previous and current command 3 + 3, switch instant, wheel speeds 4,
    // magnetometer 3, two u32 (wheel count, magnetometer valid), publish stamp.
    assert_eq!(std::mem::size_of::<SensorSample>(), 8 * 2 + 8 * 9 + 4 * 2 + 8 * 6 + 8 + 8 * 7 + 4 * 2 + 8);
    // Estimate: + wheel speeds 4, field 3, two u32, torque effectiveness 9,
    // star-tracker alignment 3 and its σ 3.
    assert_eq!(std::mem::size_of::<Estimate>(), 8 * 4 + 4 * 2 + 8 * (4 + 3 * 5 + 225) + 8 + 8 * 7 + 4 * 2 + 8 * 15);
    // Command: tick, t_ns, torque 3, four u32, wheel torques 4, dipole 3, four timing stamps.
    assert_eq!(std::mem::size_of::<Command>(), 8 * 2 + 24 + 16 + 8 * 7 + 32);
}
