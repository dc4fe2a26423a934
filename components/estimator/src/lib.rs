//! finepoint-estimator: the multiplicative extended Kalman filter (MEKF) that
//! estimates attitude, body rate, gyro bias, external torque and its rate
//! from gyro, star tracker and telescope samples (PHYSICS.md, "Estimator").
//!
//! Empty for now: it arrives with the closed-loop issue.
