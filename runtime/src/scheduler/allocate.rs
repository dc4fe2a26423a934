//! `run --external controller --external-command body_torque` with
//! reaction wheels: the outside controller commands a body torque
//! (`Command.torque_b_nm`) and the scheduler turns it into wheel motor
//! torques and a magnetorquer dipole with the *flight model's* wheel set —
//! the same [`WheelCommander`] (allocation, null-space law, friction
//! compensation, LSB, desaturation, gyroscopic compensation) the built-in
//! controller runs after its law. The Command the plant applies, records
//! and reports back to the estimator is the allocated one: `torque_b_nm`
//! becomes the net torque the allocation achieves by the flight model.
//!
//! Its inputs are what flight software has on board at tick k: the
//! tachometers and magnetometer of the tick's SensorSample and the
//! estimate's body rate (the gyro's, bias-corrected by nothing, when the
//! estimate is not valid).

use super::RunError;
use crate::scenario::Scenario;
use finepoint_controller::wheels::WheelCommander;
use finepoint_msgs::{status, Command, Estimate, SensorSample};
use nalgebra::Vector3;

/// The flight model's wheel set, allocating an external body torque.
pub struct BodyTorqueAllocation {
    commander: WheelCommander,
}

impl BodyTorqueAllocation {
    /// The allocation of `scn`'s flight model, or None with the ideal torquer.
    pub fn new(scn: &Scenario) -> Result<Option<Self>, RunError> {
        let flight = scn.flight_model().map_err(|e| RunError::Build(e.to_string()))?;
        let commander = flight.wheel_commander(&scn.controller).map_err(|e| RunError::Build(e.to_string()))?;
        Ok(commander.map(|commander| Self { commander }))
    }

    /// Turn `cmd`'s body torque into wheel torques and a dipole, in place
    /// (a command with no estimate behind it, or a sample without wheels,
    /// is left as it is).
    pub fn apply(&self, sample: &SensorSample, estimate: &Estimate, cmd: &mut Command) {
        if sample.wheel_count == 0 || cmd.status == status::NO_ESTIMATE {
            return;
        }
        let omega_b_rad_s = Vector3::from(if estimate.valid != 0 && estimate.tick == sample.tick {
            estimate.omega_b_rad_s
        } else {
            sample.gyro_rad_s
        });
        let field_b_t = Vector3::from(sample.magnetometer_b_t);
        let torque_b_nm = Vector3::from(cmd.torque_b_nm);
        let c = self.commander.command(
            &torque_b_nm,
            &sample.wheel_speed_rad_s,
            &field_b_t,
            sample.magnetometer_valid != 0,
            &omega_b_rad_s,
        );
        cmd.wheel_torque_nm = c.wheel_torque_nm;
        cmd.dipole_b_am2 = c.dipole_b_am2.into();
        cmd.torque_b_nm = c.achieved_b_nm.into();
    }
}
