//! The JSON body of each MCAP channel's message for one tick. Numbers are
//! written by serde_json (shortest round-trip form), so each parses to the
//! same f64 as the CSV export's text of it.

use crate::record::{applied_columns, applied_of, field_values, Exported, FieldValue};
use crate::run_report::{hop_ns, TickMetrics, TrajectoryRow};
use crate::scheduler::TickRecord;
use finepoint_plant::frames::quat_to_wxyz;
use serde::Serialize;

fn value(buf: &mut Vec<u8>, v: FieldValue) {
    let written = match v {
        FieldValue::U64(x) => serde_json::to_writer(&mut *buf, &x),
        FieldValue::U32(x) => serde_json::to_writer(&mut *buf, &x),
        FieldValue::F64(x) => serde_json::to_writer(&mut *buf, &x),
    };
    written.expect("a number serialises into a Vec");
}

fn key(buf: &mut Vec<u8>, first: &mut bool, name: &str) {
    buf.push(if std::mem::take(first) { b'{' } else { b',' });
    serde_json::to_writer(&mut *buf, name).expect("a str serialises into a Vec");
    buf.push(b':');
}

/// A wire message: one key per deterministic field (an array for an array
/// field, its CSV columns `name_0`, `name_1`, … in order), then its timing
/// stamps, as the CSV export names them.
pub fn wire<T: Exported>(buf: &mut Vec<u8>, m: &T) {
    buf.clear();
    let mut first = true;
    for (spec, elems) in field_values(m) {
        key(buf, &mut first, spec.name);
        if spec.count == 1 {
            value(buf, elems[0]);
        } else {
            buf.push(b'[');
            for (i, v) in elems.into_iter().enumerate() {
                if i > 0 {
                    buf.push(b',');
                }
                value(buf, v);
            }
            buf.push(b']');
        }
    }
    for (name, v) in T::TIMING.iter().zip(m.timing()) {
        key(buf, &mut first, name);
        value(buf, FieldValue::U64(v));
    }
    buf.push(b'}');
}

/// What the actuator applied: applied.csv's columns, by name.
pub fn applied(buf: &mut Vec<u8>, r: &TickRecord) {
    buf.clear();
    let mut first = true;
    for (name, v) in applied_columns(r.sample.tick, &applied_of(r)) {
        key(buf, &mut first, name);
        value(buf, v);
    }
    buf.push(b'}');
}

#[derive(Serialize)]
struct Time {
    sec: u64,
    nsec: u64,
}

#[derive(Serialize)]
struct Xyz {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Serialize)]
struct Xyzw {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

#[derive(Serialize)]
struct Pose {
    position: Xyz,
    orientation: Xyzw,
}

#[derive(Serialize)]
struct PoseInFrame<'a> {
    timestamp: Time,
    frame_id: &'a str,
    pose: Pose,
}

/// The frame the true attitude is given in (`foxglove.PoseInFrame.frame_id`).
pub const INERTIAL_FRAME_ID: &str = "eci";

/// The true attitude as a `foxglove.PoseInFrame`: the body frame's pose in
/// the inertial frame (orientation = q_bn, position at the origin).
pub fn attitude(buf: &mut Vec<u8>, r: &TickRecord) {
    buf.clear();
    let [w, x, y, z] = quat_to_wxyz(&r.truth.q_bn);
    let t_ns = r.sample.t_ns;
    let msg = PoseInFrame {
        timestamp: Time { sec: t_ns / 1_000_000_000, nsec: t_ns % 1_000_000_000 },
        frame_id: INERTIAL_FRAME_ID,
        pose: Pose { position: Xyz { x: 0.0, y: 0.0, z: 0.0 }, orientation: Xyzw { x, y, z, w } },
    };
    serde_json::to_writer(&mut *buf, &msg).expect("a pose serialises into a Vec");
}

#[derive(Serialize)]
struct Pointing {
    tick: u64,
    t_ns: u64,
    q_bn: [f64; 4],
    omega_b_rad_s: [f64; 3],
    disturbance_b_nm: [f64; 3],
    los_err_arcsec: f64,
    los_yaw_arcsec: f64,
    los_pitch_arcsec: f64,
    att_err_true_x_arcsec: f64,
    att_err_true_y_arcsec: f64,
    att_err_true_z_arcsec: f64,
}

/// The plant's truth at t_k: attitude, rate, disturbance, and the pointing
/// errors exactly as trajectory.csv has them (the same computation).
pub fn pointing(buf: &mut Vec<u8>, r: &TickRecord, m: &TickMetrics) {
    buf.clear();
    let row = TrajectoryRow::new(r, m);
    let msg = Pointing {
        tick: r.sample.tick,
        t_ns: r.sample.t_ns,
        q_bn: quat_to_wxyz(&r.truth.q_bn),
        omega_b_rad_s: r.truth.omega_b_rad_s.into(),
        disturbance_b_nm: r.truth.disturbance_b_nm.into(),
        los_err_arcsec: row.los_err_arcsec,
        los_yaw_arcsec: row.los_yaw_arcsec,
        los_pitch_arcsec: row.los_pitch_arcsec,
        att_err_true_x_arcsec: row.att_err_true_x_arcsec,
        att_err_true_y_arcsec: row.att_err_true_y_arcsec,
        att_err_true_z_arcsec: row.att_err_true_z_arcsec,
    };
    serde_json::to_writer(&mut *buf, &msg).expect("the truth serialises into a Vec");
}

#[derive(Serialize)]
struct Latency {
    tick: u64,
    sensors_to_estimator_ns: Option<u64>,
    estimator_compute_ns: Option<u64>,
    estimator_to_controller_ns: Option<u64>,
    controller_compute_ns: Option<u64>,
    controller_solve_ns: Option<u64>,
    controller_to_scheduler_ns: Option<u64>,
    end_to_end_ns: Option<u64>,
}

/// The tick's latency split, ns, from the messages' monotonic stamps by
/// the rule of summary.json's histograms; null where a stamp is missing
/// (a missed command; the scheduler's receipt, which a log does not keep).
pub fn latency(buf: &mut Vec<u8>, r: &TickRecord) {
    buf.clear();
    let (s, e, c, t) = (&r.sample, &r.estimate, &r.command, &r.timing);
    let some = |ns: u64| (ns > 0).then_some(ns);
    let msg = Latency {
        tick: s.tick,
        sensors_to_estimator_ns: hop_ns(e.received_mono_ns, s.publish_mono_ns),
        estimator_compute_ns: some(e.compute_ns),
        estimator_to_controller_ns: hop_ns(c.received_mono_ns, e.publish_mono_ns),
        controller_compute_ns: some(c.compute_ns),
        controller_solve_ns: some(c.solve_ns),
        controller_to_scheduler_ns: hop_ns(t.command_received_mono_ns, c.publish_mono_ns),
        end_to_end_ns: hop_ns(t.command_received_mono_ns, t.release_mono_ns),
    };
    serde_json::to_writer(&mut *buf, &msg).expect("the latency serialises into a Vec");
}
