//! What the plant's actuators take from a [`Command`]: the body torque (the
//! ideal torquer), the wheel motor torques and the magnetorquer dipole
//! (reaction wheels). The actuator holds all of it between commands.

use finepoint_msgs::Command;
use finepoint_plant::wheels::WheelVector;
use nalgebra::Vector3;

/// One command as the actuators see it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorCommand {
    /// Body torque, N·m (the ideal torquer; reported back to the flight side either way).
    pub torque_b_nm: Vector3<f64>,
    /// Wheel motor torques, N·m (positive accelerates wheel j about a_j).
    pub wheel_torque_nm: WheelVector,
    /// Magnetorquer dipole, body frame, A·m².
    pub dipole_b_am2: Vector3<f64>,
}

impl ActuatorCommand {
    /// The actuator fields of `c`.
    pub fn from_command(c: &Command) -> Self {
        Self {
            torque_b_nm: Vector3::from(c.torque_b_nm),
            wheel_torque_nm: c.wheel_torque_nm,
            dipole_b_am2: Vector3::from(c.dipole_b_am2),
        }
    }

    /// Write the actuator fields into `c` (a HELD stand-in after a miss).
    pub fn fill(&self, c: &mut Command) {
        c.torque_b_nm = self.torque_b_nm.into();
        c.wheel_torque_nm = self.wheel_torque_nm;
        c.dipole_b_am2 = self.dipole_b_am2.into();
    }
}

/// A body-torque command alone (the ideal torquer's).
impl From<Vector3<f64>> for ActuatorCommand {
    fn from(torque_b_nm: Vector3<f64>) -> Self {
        Self { torque_b_nm, ..Self::default() }
    }
}
