//! Real-time settings of a scenario (TOML `[timing]`): the deadline, the
//! computational delay in simulated time, when a command takes effect, and
//! the test knobs that make a controller slow or make it die.

use super::ClockConfig;
use finepoint_plant::validate::{in_range, ConfigError};
use serde::{Deserialize, Serialize};

/// When a new command takes effect within its period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ApplyCommand {
    /// `compute_delay_s` after t_k, in every mode (default).
    #[default]
    AfterDelay,
    /// Paced mode only: at the simulated instant of the command's measured
    /// arrival, (arrival − release) × speedup after t_k, rounded to the
    /// nearest plant step — real latency changes the physics. A missed
    /// command is not applied (the last one is held). `compute_delay_s` is
    /// then only what the controller assumes (it predicts over it).
    AtArrival,
}

/// Real-time settings (TOML `[timing]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimingConfig {
    /// Deadline of a tick's command as a fraction of the period (paced mode), default 0.5.
    pub deadline_fraction: f64,
    /// Computational delay in simulated time, s (default 0): the command of
    /// tick k takes effect at t_k + compute_delay_s; until then the previous
    /// command is held. A whole number of `clock.plant_step_s`, at least one
    /// step short of `clock.period_s`. The controller knows it and predicts
    /// its state over it — in `at_arrival` mode too, where it is the latency
    /// the controller assumes while the plant applies each command at its
    /// measured arrival.
    pub compute_delay_s: f64,
    /// When a command takes effect: "after_delay" (default) or "at_arrival" (paced).
    pub apply_command: ApplyCommand,
    /// Test knob: extra wall-clock compute delay the controller adds, s (default 0).
    pub controller_delay_s: f64,
    /// Apply the controller delay only on ticks divisible by this (default 1: every tick).
    pub controller_delay_every: u64,
    /// Test knob: the controller *process* exits abruptly at this tick (iceoryx2 runs only).
    pub controller_exit_at_tick: Option<u64>,
    /// Test knob: the controller's command of this tick carries a NaN torque.
    pub controller_nan_at_tick: Option<u64>,
    /// Wall-clock seconds a peer may stay silent before the run fails (default 2).
    pub peer_timeout_s: f64,
    /// Paced mode: the run fails after this many deadline misses in a row (default 10).
    pub max_consecutive_misses: u64,
    /// Paced mode: wall-clock time the controller keeps back before each
    /// command's deadline, s (default 2e-4): a solve must end by the
    /// deadline less this, which leaves room for the one iteration a solve
    /// may overrun its budget by, the LQR fallback, the publish and the hop
    /// to the scheduler. Below the deadline budget (checked when a paced run starts).
    pub publish_margin_s: f64,
}

/// The most ticks a run may have. Memory does not grow with ticks (each
/// finished tick streams to its consumers and is dropped); the files do:
/// trajectory.csv takes ≈ 0.45 kB per tick and a `--record` log ≈ 2.5 kB,
/// so this bounds a run's files at ≈ 45 GB (≈ 250 GB with a log).
pub const MAX_TICKS: f64 = 1e8;

/// Reject a clock whose `duration_s / period_s` exceeds [`MAX_TICKS`] (keys are full paths).
pub fn check_tick_count(clock: &ClockConfig) -> Result<(), ConfigError> {
    let ticks = (clock.duration_s / clock.period_s).round();
    if ticks > MAX_TICKS {
        return Err(ConfigError::new(
            "clock.duration_s",
            clock.duration_s,
            format!(
                "at most {MAX_TICKS} ticks (clock.duration_s / clock.period_s = {ticks}); shorten the run or lengthen clock.period_s"
            ),
        ));
    }
    Ok(())
}

impl Default for TimingConfig {
    fn default() -> Self {
        Self {
            deadline_fraction: 0.5,
            compute_delay_s: 0.0,
            apply_command: ApplyCommand::AfterDelay,
            controller_delay_s: 0.0,
            controller_delay_every: 1,
            controller_exit_at_tick: None,
            controller_nan_at_tick: None,
            peer_timeout_s: 2.0,
            max_consecutive_misses: 10,
            publish_margin_s: 2e-4,
        }
    }
}

impl TimingConfig {
    /// `peer_timeout_s` as a duration.
    pub fn peer_timeout(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(self.peer_timeout_s)
    }

    /// Plant steps between t_k and the instant a command takes effect
    /// (after-delay mode).
    pub fn delay_steps(&self, clock: &ClockConfig) -> usize {
        (self.compute_delay_s / clock.plant_step_s).round() as usize
    }

    /// Reject bad values (keys relative to `[timing]`).
    pub fn validate(&self, clock: &ClockConfig) -> Result<(), ConfigError> {
        in_range("deadline_fraction", self.deadline_fraction, 0.01, 1.0)?;
        let d = self.compute_delay_s;
        if !(d.is_finite() && d >= 0.0 && d < clock.period_s) {
            return Err(ConfigError::new(
                "compute_delay_s",
                d,
                format!("a finite number in [0, clock.period_s = {}) s", clock.period_s),
            ));
        }
        let steps = d / clock.plant_step_s;
        if steps.round() as usize >= clock.steps_per_tick() {
            return Err(ConfigError::new(
                "compute_delay_s",
                d,
                format!(
                    "fewer plant steps than a period: below clock.period_s = {} s by at least one clock.plant_step_s",
                    clock.period_s
                ),
            ));
        }
        if (steps - steps.round()).abs() > 1e-9 * steps.max(1.0) {
            return Err(ConfigError::new(
                "compute_delay_s",
                d,
                format!("a multiple of clock.plant_step_s = {} s (the plant's internal step must divide it)", clock.plant_step_s),
            ));
        }
        in_range("controller_delay_s", self.controller_delay_s, 0.0, 60.0)?;
        in_range("peer_timeout_s", self.peer_timeout_s, 0.1, 3600.0)?;
        in_range("publish_margin_s", self.publish_margin_s, 0.0, 3600.0)?;
        if self.max_consecutive_misses == 0 {
            return Err(ConfigError::new("max_consecutive_misses", 0, "an integer ≥ 1"));
        }
        if self.controller_delay_every == 0 {
            return Err(ConfigError::new("controller_delay_every", 0, "an integer ≥ 1"));
        }
        Ok(())
    }
}
