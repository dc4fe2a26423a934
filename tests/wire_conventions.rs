//! The conventions of docs/wire-contract.md, as worked numbers an outside
//! team can check its own code against: a quaternion, the boresight it
//! gives, the attitude error and the telescope angles it gives. The
//! numbers are computed here with finepoint's own functions (the plant's
//! frames, the telescope's angles) — and each is first checked against a
//! closed form written out by hand (rotations by a known angle about a
//! known axis), so the page states what the code does and the code does
//! what the page's formulas say. `FINEPOINT_BLESS=1 cargo test --release
//! --test wire_conventions` rewrites the section.

mod generated_doc;

use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::frames::{attitude_error_rad, body_to_inertial, inertial_to_body, quat_from_wxyz, quat_to_wxyz};
use finepoint_sensors::telescope::los_angles_rad;
use nalgebra::{UnitQuaternion, Vector3};
use std::fmt::Write as _;
use std::path::Path;

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

/// The worked examples, each checked against its closed form.
fn examples() -> String {
    let mut s = String::new();
    // 1. A body turned 30° about inertial z: q_bn = (cos 15°, 0, 0, sin 15°).
    let half = 15f64.to_radians();
    let q_bn = quat_from_wxyz([half.cos(), 0.0, 0.0, half.sin()]);
    let boresight_n = body_to_inertial(&q_bn, &Vector3::x());
    let (c, sn) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    assert!(close(&boresight_n, &Vector3::new(c, sn, 0.0), 1e-15), "body +x of a +30° yaw is (cos 30°, sin 30°, 0)");
    let n_x_in_b = inertial_to_body(&q_bn, &Vector3::x());
    assert!(close(&n_x_in_b, &Vector3::new(c, -sn, 0.0), 1e-15));
    let w = quat_to_wxyz(&q_bn);
    writeln!(s, "1. **A quaternion and its boresight.** A body turned +30° about inertial z (right-handed):").unwrap();
    writeln!(s, "   `q_bn` = ({:.9}, {:.9}, {:.9}, {:.9}) = (cos 15°, 0, 0, sin 15°).", w[0], w[1], w[2], w[3]).unwrap();
    writeln!(
        s,
        "   Its boresight, body +x, in inertial components: `q_bn ⊗ (0, 1, 0, 0) ⊗ q_bn*` = ({:.9}, {:.9}, {:.9}).",
        boresight_n.x, boresight_n.y, boresight_n.z
    )
    .unwrap();
    writeln!(
        s,
        "   Inertial x in body components: `q_bn* ⊗ (0, 1, 0, 0) ⊗ q_bn` = ({:.9}, {:.9}, {:.9}).",
        n_x_in_b.x, n_x_in_b.y, n_x_in_b.z
    )
    .unwrap();

    // 2. The attitude error of a body 10″ off the target about body y.
    let q_rn = q_bn;
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 10.0 * ARCSEC_RAD);
    let q_bn2 = q_rn * tilt;
    let theta = attitude_error_rad(&q_rn, &q_bn2) / ARCSEC_RAD;
    assert!(close(&theta, &Vector3::new(0.0, 10.0, 0.0), 1e-9), "θ = rotation vector of q_rn* ⊗ q_bn, body frame: {theta}");
    let wrong = attitude_error_rad(&q_bn2, &q_rn) / ARCSEC_RAD;
    let w2 = quat_to_wxyz(&q_bn2);
    writeln!(
        s,
        "2. **The attitude error.** The target `q_rn` = the quaternion above; the body is 10″ off it about its own y axis,"
    )
    .unwrap();
    writeln!(s, "   `q_bn = q_rn ⊗ (cos 5″, 0, sin 5″, 0)` = ({:.12}, {:.12}, {:.12}, {:.12}).", w2[0], w2[1], w2[2], w2[3])
        .unwrap();
    writeln!(
        s,
        "   θ = rotation vector of `q_rn* ⊗ q_bn` (short way) = ({:.6}, {:.6}, {:.6})″ in body axes; a controller drives θ to 0.",
        theta.x, theta.y, theta.z
    )
    .unwrap();
    writeln!(
        s,
        "   The other order, `q_bn* ⊗ q_rn`, gives ({:.6}, {:.6}, {:.6})″: the opposite sign, and a loop that diverges.",
        wrong.x, wrong.y, wrong.z
    )
    .unwrap();

    // 3. The telescope angles that body sees of a guide star on the target.
    let star_n = body_to_inertial(&q_rn, &Vector3::x());
    let s_b = inertial_to_body(&q_bn2, &star_n);
    let e = 10.0 * ARCSEC_RAD;
    assert!(close(&s_b, &Vector3::new(e.cos(), 0.0, e.sin()), 1e-15), "a +10″ tilt about y sees the star +10″ towards +z");
    let los = los_angles_rad(&s_b).map(|a| a / ARCSEC_RAD);
    assert!((los[0]).abs() < 1e-9 && (los[1] - 10.0).abs() < 1e-9, "{los:?}");
    writeln!(
        s,
        "3. **The telescope's angles.** The guide star on the target (inertial direction = body +x of `q_rn`) seen from that body: \
`s_b` = ({:.12}, {:.12}, {:.12}); `telescope_los_rad` = (atan2(s_y, s_x), atan2(s_z, s_x)) = ({:.6}, {:.6})″.",
        s_b.x, s_b.y, s_b.z, los[0], los[1]
    )
    .unwrap();
    writeln!(
        s,
        "   For small errors the angles are (−θ_z, +θ_y) of the body-frame error: a filter with `q = q̂ ⊗ δq(δθ)` corrects \
δθ_y = r₁ and δθ_z = −r₀ from the residual r = measured − predicted."
    )
    .unwrap();
    s
}

#[test]
fn the_worked_examples_match_the_code() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/wire-contract.md");
    generated_doc::check_page(&path, &[("conventions", examples())], "wire_conventions");
}
