//! Reaction wheels as a plant model: a configurable wheel set (3 orthogonal
//! or 4 in a pyramid) with torque and speed limits, viscous and Coulomb
//! friction, torque-command quantization, white torque noise and static and
//! dynamic imbalance, and the body-plus-wheels dynamics that carry the
//! wheel speeds as states. Scenarios select it with `[actuator] kind =
//! "reaction_wheels"` (finepoint_runtime's PlantSim); the ideal torquer
//! ([`crate::actuator`]) stays the default and is untouched.
//!
//! ```
//! use finepoint_plant::attitude::AttitudeState;
//! use finepoint_plant::spacecraft::Spacecraft;
//! use finepoint_plant::wheels::{WheelSetConfig, WheeledBody, WheeledState};
//! use nalgebra::{UnitQuaternion, Vector3};
//! use rand::SeedableRng;
//!
//! let mut phases = rand::rngs::StdRng::seed_from_u64(7);
//! let set = WheelSetConfig::default().build(&mut phases).unwrap();
//! // 5000 rpm needs steps of at most 1.2 ms; the 10 ms default is refused.
//! assert!(WheeledBody::new(Spacecraft::default().inertia_b_kg_m2, set.clone(), 0.01).is_err());
//! let body = WheeledBody::new(Spacecraft::default().inertia_b_kg_m2, set, 0.001).unwrap();
//! let att = AttitudeState { q_bn: UnitQuaternion::identity(), omega_b_rad_s: Vector3::zeros() };
//! let s0 = WheeledState::new(att, [0.0; 4]);
//! // Spin wheel x up with +1 mN·m for 1 s: the body turns the other way.
//! let mut s = s0;
//! for _ in 0..1000 {
//!     s = body.step(&s, &[1e-3, 0.0, 0.0, 0.0], &[0.0; 4], &Vector3::zeros()).0;
//! }
//! assert!(s.speed_rad_s[0] > 10.0 && s.attitude.omega_b_rad_s.x < 0.0);
//! ```

mod config;
mod dynamics;
mod motor;
mod scaling;
mod set;

pub use config::{WheelLayout, WheelSetConfig, RPM_TO_RAD_S};
pub use dynamics::{WheelStepReport, WheeledBody, WheeledState};
pub use scaling::{
    scaled_defaults, ScaledWheelDefaults, REFERENCE_INERTIA_KG_M2, REFERENCE_SPEED_LIMIT_RPM, REFERENCE_TORQUE_LIMIT_NM,
};
pub use set::{Wheel, WheelSet, WheelVector, MAX_WHEELS, MIN_STEPS_PER_REVOLUTION};
