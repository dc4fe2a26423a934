//! finepoint-controller: the model-predictive controller on clarabel and the
//! LQR baseline it is measured against (PHYSICS.md, "Controller").
//!
//! Both act on the attitude-error dynamics linearised about an inertially
//! fixed target, x = [θ_err, ω], discretised exactly (zero-order hold) at
//! the control period. The estimated disturbance enters like the control
//! torque, x⁺ = A x + B (u + τ̂), so both laws weigh the *net* torque
//! u + τ̂ (the part of u that does not cancel the estimated disturbance):
//! without active limits the MPC then equals the LQR law u = −K x − τ̂
//! exactly, and neither leaves a steady-state offset.
//!
//! ```
//! use finepoint_controller::{ControlInput, ControllerConfig, Lqr, PointingModel};
//! use nalgebra::{Matrix3, Vector3};
//! let model = PointingModel::new(&Matrix3::from_diagonal(&Vector3::new(0.0417, 0.0833, 0.1083)), 1.0);
//! let lqr = Lqr::new(&model, &ControllerConfig::default()).unwrap();
//! let u = lqr.control(&ControlInput::at_rest(Vector3::new(1e-6, 0.0, 0.0)));
//! // A positive error about x is pushed back with a negative torque about x.
//! assert!(u.x < 0.0 && u.y == 0.0 && u.z == 0.0);
//! ```

#![warn(missing_docs)]

mod config;
mod dare;
mod lqr;
mod model;
pub mod mpc;
mod riccati;
pub mod wheels;

pub use config::{ControllerConfig, ControllerKind, SolverPreset};
pub use dare::{solve_dare, DareError};
pub use lqr::{ControlInput, Lqr};
pub use model::PointingModel;
pub use mpc::{Mpc, MpcError, MpcOutput, MpcStatus, RawHorizon};
pub use riccati::finite_horizon_gain;
