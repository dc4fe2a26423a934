//! The JSON Schema of each channel (MCAP schema encoding `jsonschema`):
//! the wire messages' schemas are generated from their field lists, so a
//! new wire field appears in the export and its schema together.

use crate::record::{applied_columns, field_values, Applied, Exported};
use finepoint_msgs::FieldKind;
use serde_json::{json, Map, Value};

fn integer(description: &str) -> Value {
    json!({ "type": "integer", "minimum": 0, "description": description })
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn numbers(n: usize, description: &str) -> Value {
    json!({ "type": "array", "items": { "type": "number" }, "minItems": n, "maxItems": n, "description": description })
}

fn nullable_ns(description: &str) -> Value {
    json!({ "type": ["integer", "null"], "minimum": 0, "description": description })
}

/// An object schema whose properties are all required.
fn object(title: &str, description: &str, props: Vec<(&str, Value)>) -> Value {
    let required: Vec<&str> = props.iter().map(|(k, _)| *k).collect();
    let properties: Map<String, Value> = props.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    json!({ "title": title, "description": description, "type": "object", "properties": properties, "required": required })
}

/// A wire message's schema: one property per deterministic field (arrays
/// of fixed length), then the timing stamps; `sample` gives the types.
pub fn wire<T: Exported>(title: &str, description: &str, sample: &T) -> Value {
    let mut props = Vec::new();
    for (spec, _) in field_values(sample) {
        let kind = match spec.kind {
            FieldKind::F64 => "number",
            FieldKind::U64 | FieldKind::U32 => "integer",
        };
        let one = json!({ "type": kind });
        props.push((
            spec.name,
            if spec.count == 1 {
                one
            } else {
                json!({ "type": "array", "items": one, "minItems": spec.count, "maxItems": spec.count })
            },
        ));
    }
    for name in T::TIMING {
        props.push((name, integer("CLOCK_MONOTONIC stamp or duration, ns (timing only, 0 when not taken)")));
    }
    object(title, description, props)
}

/// The applied channel's schema: applied.csv's columns.
pub fn applied() -> Value {
    let props = applied_columns(0, &Applied::default())
        .map(|(name, v)| match v {
            crate::record::FieldValue::F64(_) => {
                (name, number("torque the actuator produced over the interval, body frame, N·m"))
            }
            _ => (name, integer("tick, flag (0/1) or plant steps before the command took effect")),
        })
        .to_vec();
    object("finepoint.Applied", "What the actuator applied over [t_k, t_k+1) and what was missing", props)
}

/// `foxglove.PoseInFrame` (Foxglove's well-known schema; the optional
/// `message_id` and `lineage` are not written).
pub fn pose_in_frame() -> Value {
    let time = json!({ "type": "object", "title": "time", "properties": {
        "sec": { "type": "integer", "minimum": 0 },
        "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 } },
        "description": "simulated time t_k" });
    let xyz = object(
        "foxglove.Vector3",
        "position, m (the origin: attitude only)",
        vec![("x", number("x")), ("y", number("y")), ("z", number("z"))],
    );
    let quat = object(
        "foxglove.Quaternion",
        "q_bn, body relative to inertial",
        vec![("x", number("x")), ("y", number("y")), ("z", number("z")), ("w", number("w (scalar)"))],
    );
    let pose = object("foxglove.Pose", "the body frame in frame_id", vec![("position", xyz), ("orientation", quat)]);
    object(
        "foxglove.PoseInFrame",
        "A timestamped pose for an object or reference frame in 3D space",
        vec![
            ("timestamp", time),
            ("frame_id", json!({ "type": "string", "description": "eci: Earth-centred inertial, mean equator of J2000" })),
            ("pose", pose),
        ],
    )
}

/// The truth channel's schema.
pub fn pointing() -> Value {
    object(
        "finepoint.TruthPointing",
        "The plant's true state and pointing errors at t_k (as trajectory.csv)",
        vec![
            ("tick", integer("control tick k")),
            ("t_ns", integer("simulated time t_k, ns")),
            ("q_bn", numbers(4, "true attitude, body relative to inertial, scalar-first [w, x, y, z]")),
            ("omega_b_rad_s", numbers(3, "true body rate relative to inertial, body frame, rad/s")),
            ("disturbance_b_nm", numbers(3, "true environmental disturbance torque, body frame, N·m")),
            ("los_err_arcsec", number("true line-of-sight error, arcsec")),
            ("los_yaw_arcsec", number("true LOS angle of the target about body z, arcsec")),
            ("los_pitch_arcsec", number("true LOS angle of the target about body -y, arcsec")),
            ("att_err_true_x_arcsec", number("true attitude error about body x, arcsec")),
            ("att_err_true_y_arcsec", number("about y, arcsec")),
            ("att_err_true_z_arcsec", number("about z, arcsec")),
        ],
    )
}

/// The latency channel's schema.
pub fn latency() -> Value {
    object(
        "finepoint.LatencySplit",
        "Where the tick's wall-clock time went, ns (null: a stamp was not taken)",
        vec![
            ("tick", integer("control tick k")),
            ("sensors_to_estimator_ns", nullable_ns("sensor sample published -> estimator received it")),
            ("estimator_compute_ns", nullable_ns("estimator compute time")),
            ("estimator_to_controller_ns", nullable_ns("estimate published -> controller received it")),
            ("controller_compute_ns", nullable_ns("controller compute time")),
            ("controller_solve_ns", nullable_ns("solver call alone")),
            ("controller_to_scheduler_ns", nullable_ns("command published -> scheduler received it (run only)")),
            ("end_to_end_ns", nullable_ns("tick released -> command received (run only)")),
        ],
    )
}
