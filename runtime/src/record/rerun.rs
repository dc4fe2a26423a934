//! The plant of a log re-run from its recorded seeds, fed the recorded
//! commands at the recorded switch steps: what `replay --full` compares
//! and where an export finds the truth the log does not hold.

use super::reader::LoggedTick;
use crate::plant_sim::{ActuatorCommand, Interval, PlantSim, Truth};
use crate::scenario::Scenario;
use crate::scheduler::RunError;
use finepoint_msgs::SensorSample;
use nalgebra::Vector3;

/// What the re-run plant gave for one logged tick.
#[derive(Debug, Clone, Copy)]
pub struct RerunTick {
    /// The sensor sample this build's plant produces at t_k (a faithful
    /// re-run equals the recorded one in every deterministic field).
    pub sample: SensorSample,
    /// The true state at t_k.
    pub truth: Truth,
    /// The torque the actuator produced over the interval, body frame, N·m.
    pub applied_b_nm: Vector3<f64>,
    /// What happened inside [t_k, t_k+1).
    pub interval: Interval,
}

/// The plant of a scenario, stepped tick by tick through a log.
pub struct PlantRerun(PlantSim);

impl PlantRerun {
    /// The plant of `scn` (the log header's scenario) at t = 0.
    pub fn new(scn: &Scenario) -> Result<Self, RunError> {
        PlantSim::new(scn).map(Self).map_err(|e| RunError::Build(e.to_string()))
    }

    /// Sample at t_k, then integrate [t_k, t_k+1) with `t`'s recorded
    /// command switched in after its recorded switch steps.
    pub fn step(&mut self, t: &LoggedTick) -> RerunTick {
        let (sample, truth) = self.0.sample();
        let (applied_b_nm, interval) =
            self.0.advance(&ActuatorCommand::from_command(&t.command), t.applied.switch_steps as usize);
        RerunTick { sample, truth, applied_b_nm, interval }
    }
}
