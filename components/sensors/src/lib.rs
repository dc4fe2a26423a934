//! finepoint-sensors: what the spacecraft can know about its attitude —
//! a gyro (Farrenkopf model), a star tracker, the telescope's guide-star
//! sensor, a magnetometer and the wheel tachometers — and the sensing budget that sets the telescope's noise from
//! photon and detector statistics (single guide star, or all the starlight
//! in the field).
//!
//! Every noise source takes a caller-owned seeded generator; nothing here
//! reads a clock or keeps global state.
//!
//! ```
//! use finepoint_sensors::budget::SensingBudget;
//! // The PHYSICS.md reference: 85 mm aperture, m_V = 11 guide star, 1 Hz.
//! let e = SensingBudget::default().single_star(85.0, 11.0, 1.0).unwrap();
//! assert!((e.signal_e - 535.0).abs() < 1.0);
//! assert!((e.sigma_arcsec() - 0.0204).abs() < 0.0204 * 0.01);
//! ```

#![warn(missing_docs)]

pub mod budget;
pub mod grasp;
pub mod gyro;
pub mod magnetometer;
pub mod noise;
pub mod star_tracker;
pub mod tachometer;
pub mod telescope;
