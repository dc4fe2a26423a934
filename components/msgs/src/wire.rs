//! The wire tables of the messages: every field with its unit and meaning,
//! offsets from `offset_of!` (see [`crate::layout`]). `docs/wire-contract.md`
//! is generated from these by `tests/wire_contract.rs`.

use crate::layout::wire_layout;
use crate::{Command, Estimate, Hello, HelloReply, SensorSample, ERROR_STATES, MAX_WHEELS, REASON_BYTES, TYPE_NAME_BYTES};

wire_layout!(SensorSample, "finepoint::SensorSample::v4", {
    tick: u64, "-", "control tick k; u64::MAX = stop";
    t_ns: u64, "ns", "simulation time t_k";
    gyro_rad_s: [f64; 3], "rad/s", "gyro rate, body frame";
    star_tracker_q_bn: [f64; 4], "-", "star tracker q̃_bn, scalar first";
    telescope_los_rad: [f64; 2], "rad", "guide-star line-of-sight angles";
    telescope_valid: u32, "-", "1 = star in the telescope's field";
    star_tracker_valid: u32, "-", "1 = star tracker solution";
    command_previous_b_nm: [f64; 3], "N·m", "command held over [t_k−2, t_k−1)";
    command_current_b_nm: [f64; 3], "N·m", "command switched to in [t_k−1, t_k)";
    command_switch_ns: u64, "ns", "switch instant after t_k−1";
    wheel_speed_rad_s: [f64; 4], "rad/s", "wheel tachometers, relative to the body (0 = no wheel)";
    magnetometer_b_t: [f64; 3], "T", "geomagnetic field, body frame";
    wheel_count: u32, "-", "reaction wheels (0 = ideal torquer, 3 or 4)";
    magnetometer_valid: u32, "-", "1 = magnetometer sample";
    publish_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC at publish";
});

wire_layout!(Estimate, "finepoint::Estimate::v4", {
    tick: u64, "-", "tick k of the SensorSample answered; u64::MAX = stop";
    t_ns: u64, "ns", "simulation time t_k";
    valid: u32, "-", "1 = filter initialised";
    rejected: u32, "-", "innovation-gate bits (finepoint_msgs::rejected)";
    q_bn: [f64; 4], "-", "estimated q̂_bn, scalar first";
    omega_b_rad_s: [f64; 3], "rad/s", "estimated body rate";
    gyro_bias_rad_s: [f64; 3], "rad/s", "estimated gyro bias";
    torque_b_nm: [f64; 3], "N·m", "estimated external torque, body frame";
    torque_rate_b_nm_s: [f64; 3], "N·m/s", "its rate of change";
    actuator_command_b_nm: [f64; 3], "N·m", "command the actuator reports holding";
    wheel_speed_rad_s: [f64; 4], "rad/s", "wheel speeds relative to the body (tachometers)";
    magnetic_field_b_t: [f64; 3], "T", "geomagnetic field, body frame (magnetometer)";
    wheel_count: u32, "-", "reaction wheels (0 = ideal torquer)";
    magnetic_field_valid: u32, "-", "1 = magnetic_field_b_t holds a sample";
    torque_effectiveness: [f64; 9], "-", "3×3 row-major E: the body responds to command u as the flight model to E·u";
    star_tracker_alignment_rad: [f64; 3], "rad", "estimated star-tracker alignment to the telescope, rotation vector";
    star_tracker_alignment_sigma_rad: [f64; 3], "rad", "its 1σ per axis";
    covariance: [f64; ERROR_STATES * ERROR_STATES], "mixed", "15×15 row-major over [δθ, δω, δb, δτ, δτ̇]";
    compute_ns: u64, "ns", "timing: estimator compute time";
    received_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC when the input arrived";
    publish_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC at publish";
});

wire_layout!(Command, "finepoint::Command::v4", {
    tick: u64, "-", "tick k of the Estimate answered; u64::MAX = stop";
    t_ns: u64, "ns", "simulation time t_k";
    torque_b_nm: [f64; 3], "N·m", "commanded body torque for [t_k, t_k+1)";
    iterations: u32, "-", "solver iterations (0 if none)";
    status: u32, "-", "finepoint_msgs::status code";
    fallback: u32, "-", "1 = fallback law replaced a failed solve";
    reserved: u32, "-", "always 0";
    wheel_torque_nm: [f64; 4], "N·m", "wheel motor torques (body feels −τ_j a_j)";
    dipole_b_am2: [f64; 3], "A·m²", "magnetorquer dipole, body frame";
    solve_ns: u64, "ns", "timing: solve time";
    compute_ns: u64, "ns", "timing: controller compute time";
    received_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC when the input arrived";
    publish_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC at publish";
});

wire_layout!(Hello, "finepoint::Hello::v4", {
    magic: u64, "-", "the bytes \"FPHELLO1\" as a little-endian u64";
    contract_version: u32, "-", "wire-contract version (4)";
    role: u32, "-", "1 = estimator, 2 = controller";
    pid: u32, "-", "the node's process id";
    command_mode: u32, "-", "controller: 1 = body torque, 2 = wheels; estimator: 0";
    input_type_name: [u8; TYPE_NAME_BYTES], "-", "type name read, NUL-padded UTF-8";
    input_size: u64, "bytes", "size of the message read";
    input_alignment: u64, "bytes", "alignment of the message read";
    input_layout_hash: u64, "-", "layout hash of the message read";
    output_type_name: [u8; TYPE_NAME_BYTES], "-", "type name written, NUL-padded UTF-8";
    output_size: u64, "bytes", "size of the message written";
    output_alignment: u64, "bytes", "alignment of the message written";
    output_layout_hash: u64, "-", "layout hash of the message written";
    publish_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC at publish";
});

wire_layout!(HelloReply, "finepoint::HelloReply::v4", {
    magic: u64, "-", "the bytes \"FPREPLY1\" as a little-endian u64";
    contract_version: u32, "-", "wire-contract version (4)";
    accepted: u32, "-", "1 = accepted (open the data ports), 0 = refused (see reason)";
    pid: u32, "-", "pid of the Hello answered (read only your own)";
    role: u32, "-", "role of the Hello answered (0 if unknown)";
    command_mode: u32, "-", "the run's --external-command: 1 = body torque, 2 = wheels; estimator 0";
    actuator: u32, "-", "0 = ideal torquer, 1 = reaction wheels";
    wheel_count: u32, "-", "reaction wheels (0, 3 or 4)";
    magnetorquer: u32, "-", "1 = magnetorquers present";
    period_s: f64, "s", "control period T";
    target_q_rn: [f64; 4], "-", "target attitude q_rn, scalar first (Hamilton)";
    inertia_b_kg_m2: [f64; 9], "kg·m²", "believed inertia, body frame, row-major";
    torque_limit_nm: f64, "N·m", "per-axis body torque the controller may command and always get";
    wheel_axes_b: [f64; 3 * MAX_WHEELS], "-", "wheel spin axes a_j, body frame, 3 per wheel";
    wheel_inertia_kg_m2: f64, "kg·m²", "rotor inertia about its spin axis";
    wheel_torque_limit_nm: f64, "N·m", "motor torque limit per wheel";
    wheel_speed_limit_rad_s: f64, "rad/s", "wheel speed limit, relative to the body";
    wheel_torque_lsb_nm: f64, "N·m", "torque-command quantum (0 = none)";
    wheel_viscous_nm_s_rad: f64, "N·m·s/rad", "bearing friction c_v";
    wheel_coulomb_nm: f64, "N·m", "bearing friction τ_c";
    wheel_coulomb_smoothing_rad_s: f64, "rad/s", "Ω_s of τ_c·tanh(Ω/Ω_s)";
    dipole_limit_am2: [f64; 3], "A·m²", "magnetorquer dipole limit per body axis";
    reason: [u8; REASON_BYTES], "-", "why it was refused, NUL-padded UTF-8";
    publish_mono_ns: u64, "ns", "timing: CLOCK_MONOTONIC at publish";
});
