//! Rounding the wheel commands to the drive's LSB *together*, so that the
//! rounding errors cancel where the pointing feels them.
//!
//! Each drive takes its torque in steps of one LSB (2.44e-7 N·m for the
//! RW400 class). Rounded one by one, the wheels' errors add up to a body
//! torque error of ≈ 0.33 LSB RMS per axis, held over the whole tick: on
//! the 6U that is ≈ 0.1″ of line-of-sight error per tick, and the
//! controller, chasing it, limit-cycles (measured on
//! `configs/reaction-wheels.toml` with a 0.001″ telescope and no imbalance
//! or noise: 0.165″ RMS against 0.0018″ with an unquantized drive).
//!
//! Several wheels give a choice: each may round to its nearest step or one
//! step either side, and the combinations differ in the body torque they
//! give. The one chosen minimises the weighted body-torque error
//! Σ_i w_i e_i², e = Σ_j a_j (n_j·LSB − c_j); the nearest rounding (all
//! offsets zero) is always a candidate, so the result is never worse than
//! rounding wheel by wheel. On the standard pyramid every spin-axis
//! component is ±1/√3, so the body torques reachable differ in steps of
//! LSB/√3 per axis: at best half the error of rounding one by one.
//!
//! The flight side weighs the three body axes alike (`WheelCommander`).
//! Weighing roll (about the boresight, which the telescope does not see)
//! less was measured too, on `configs/reaction-wheels.toml` seeds 1–4:
//! whole-run RMS 0.519″ against 0.522″ (mean of the four), within the
//! seeds' spread, and the mean NEES of seed 1 rose to 33.8 from 27.3.

use finepoint_plant::wheels::WheelVector;
use nalgebra::Vector3;

/// Round the motor torques `commands_nm` (already within ±`limit_nm`) of
/// the wheels on spin axes `axes_b` to multiples of `lsb_nm`, never beyond
/// the largest multiple inside the limit, choosing each wheel's step among
/// the nearest and its two neighbours so that the body-torque error has
/// the least `weight_b`-weighted square (ties: the first found, offsets
/// enumerated from all-nearest). `lsb_nm` = 0 returns the commands.
///
/// ```
/// use finepoint_controller::wheels::rounding::round_jointly;
/// use nalgebra::Vector3;
/// // Two wheels on one axis asking 0.5 LSB each: rounded one by one they
/// // give 1 LSB (0 error would need 0.5 each); together one goes up and
/// // one down.
/// let axes = [Vector3::x(), Vector3::x()];
/// let mut c = [0.5, 0.5, 0.0, 0.0];
/// round_jointly(&mut c, &axes, 1.0, 10.0, &Vector3::new(1.0, 1.0, 1.0));
/// assert_eq!(c[0] + c[1], 1.0);
/// assert!((c[0] - c[1]).abs() == 1.0);
/// ```
pub fn round_jointly(commands_nm: &mut WheelVector, axes_b: &[Vector3<f64>], lsb_nm: f64, limit_nm: f64, weight_b: &Vector3<f64>) {
    let n = axes_b.len().min(commands_nm.len());
    if lsb_nm <= 0.0 || n == 0 {
        return;
    }
    let top = (limit_nm / lsb_nm).floor();
    let nearest: Vec<f64> = commands_nm[..n].iter().map(|c| (c / lsb_nm).round().clamp(-top, top)).collect();
    let cost = |steps: &[f64]| {
        let e: Vector3<f64> = (0..n).map(|j| axes_b[j] * (steps[j] * lsb_nm - commands_nm[j])).sum();
        e.component_mul(&e).dot(weight_b)
    };
    let mut best = nearest.clone();
    let mut best_cost = cost(&best);
    let mut steps = nearest.clone();
    // Offsets −1, 0, +1 per wheel, enumerated as base-3 digits (digit 0 is
    // offset 0, so the first candidate is the nearest rounding).
    for code in 1..3usize.pow(n as u32) {
        let mut rest = code;
        for j in 0..n {
            let offset = [0.0, 1.0, -1.0][rest % 3];
            rest /= 3;
            steps[j] = (nearest[j] + offset).clamp(-top, top);
        }
        let c = cost(&steps);
        if c < best_cost {
            best_cost = c;
            best.copy_from_slice(&steps);
        }
    }
    for j in 0..n {
        commands_nm[j] = best[j] * lsb_nm;
    }
}
