//! The truth side of a run, owned by the scheduler: orbit, environment,
//! attitude dynamics, actuator and sensors, stepped on the simulation clock.
//! Each random stream (gyro, star tracker, telescope, telescope outliers;
//! with reaction wheels also the imbalance phases, the motor-torque noise
//! and the magnetometer) has its own generator derived from the scenario
//! seed ([`streams`]).
//!
//! The actuator holds each command (zero-order hold) and switches to the new
//! one a configurable number of plant steps after t_k (the computational
//! delay); it reports to the flight side which command it executed and
//! when it switched, never the torque it produced. The telescope sample at
//! t_k is the mean line of sight over its exposure [t_k−1, t_k]
//! (trapezoidal over the plant's internal steps), in the telescope's true,
//! possibly misaligned frame; the star tracker measures through its own true
//! mounting.
//!
//! With `[actuator] kind = "reaction_wheels"` the body is a
//! [`finepoint_plant::wheels::WheeledBody`] built from the true wheel set
//! ([`wheels`]): the held command's wheel torques and magnetorquer dipole act
//! instead of the body torque (same hold and switch), the magnetorquers'
//! m × B in the tilted-dipole field joins the external torque, and the
//! sample carries the tachometers, a magnetometer reading and the wheel
//! count. The ideal torquer's path is unchanged, bit for bit.

mod command;
mod interval;
mod sample;
pub mod streams;
mod truth;
mod wheels;

pub use command::ActuatorCommand;
pub use interval::Interval;
pub use truth::Truth;

use crate::scenario::{ActuatorKind, Scenario};
use crate::seeds::trial_rng;
use finepoint_plant::actuator::TorqueActuator;
use finepoint_plant::attitude::{AttitudeState, RigidBody};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::disturbances::total_torque_b_nm;
use finepoint_plant::environment::EnvironmentTrack;
use finepoint_plant::frames::quat_from_rotation_vector;
use finepoint_plant::orbit::{OrbitPropagator, OrbitState};
use finepoint_plant::spacecraft::Spacecraft;
use finepoint_plant::validate::ConfigError;
use finepoint_sensors::gyro::Gyro;
use finepoint_sensors::star_tracker::StarTracker;
use finepoint_sensors::telescope::Telescope;
use nalgebra::{UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;

/// The simulated spacecraft and its sensors.
pub struct PlantSim {
    sc: Spacecraft,
    body: RigidBody,
    actuator: TorqueActuator,
    env: EnvironmentTrack,
    att: AttitudeState,
    gyro: Gyro,
    star_tracker: StarTracker,
    telescope: Telescope,
    star_n: Vector3<f64>,
    rng: [ChaCha8Rng; 4],
    tick: u64,
    period_s: f64,
    steps_per_tick: usize,
    star_tracker_mount: UnitQuaternion<f64>,
    telescope_mount: UnitQuaternion<f64>,
    held: ActuatorCommand,
    held_applied_b_nm: Vector3<f64>,
    wheels: Option<wheels::WheelPlant>,
    /// Inverse of the true (locked-rotor) inertia.
    inertia_inv: nalgebra::Matrix3<f64>,
    report: ActuatorReport,
    exposure_mean_t: Option<Vector3<f64>>,
    /// Mean body rate over the last interval (trapezoidal), for an
    /// integrating gyro (`[gyro] integrating`).
    rate_mean_b_rad_s: Option<Vector3<f64>>,
    gyro_integrating: bool,
}

/// What the actuator reports about the interval that just ended.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ActuatorReport {
    previous_b_nm: Vector3<f64>,
    current_b_nm: Vector3<f64>,
    switch_ns: u64,
}

impl PlantSim {
    /// Build the truth side of `scn` (already validated).
    pub fn new(scn: &Scenario) -> Result<Self, ConfigError> {
        let sc = scn.true_spacecraft()?;
        let body = RigidBody::new(sc.inertia_b_kg_m2)
            .map_err(|e| ConfigError::new("true_spacecraft.inertia_kg_m2", e, "positive definite"))?;
        let q_target = scn.target.attitude();
        let a = scn.initial.attitude_error_arcsec;
        let w = scn.initial.rate_arcsec_s;
        let mut att = AttitudeState {
            q_bn: q_target * quat_from_rotation_vector(&(Vector3::from(a) * ARCSEC_RAD)),
            omega_b_rad_s: Vector3::from(w) * ARCSEC_RAD,
        };
        let rate_hz = 1.0 / scn.clock.period_s;
        let mounts = scn.sensor_mountings();
        let step_s = scn.clock.period_s / scn.clock.steps_per_tick() as f64;
        let wheels = match scn.actuator.kind {
            ActuatorKind::Ideal => None,
            ActuatorKind::ReactionWheels => Some(wheels::WheelPlant::new(scn, sc.inertia_b_kg_m2, step_s)?),
        };
        // The first samples' means (the exposure before t_0, an integrating
        // gyro's period): the mean state's (None: the instantaneous one).
        let mut initial_means = (None, None);
        let inertia_inv = sc.inertia_b_kg_m2.try_inverse().unwrap_or_else(nalgebra::Matrix3::zeros);
        if let Some(w) = &wheels {
            let j_inv = inertia_inv;
            // The configured initial state is the mean one: the wheels have
            // been spinning, so the body already carries their jitter, and
            // the first exposure and gyro period average it out.
            let (d_omega, d_theta) = w.jitter(&j_inv);
            let star_t = (att.q_bn * mounts.telescope_misalignment).inverse_transform_vector(&scn.target.direction_n());
            initial_means = (Some(star_t), Some(att.omega_b_rad_s));
            att.omega_b_rad_s += d_omega;
            att.q_bn *= quat_from_rotation_vector(&d_theta);
        }
        Ok(Self {
            body,
            actuator: TorqueActuator::new(scn.actuator.ideal_torque_limit_nm()).map_err(|e| e.under("actuator"))?,
            env: EnvironmentTrack::new(
                OrbitPropagator::new(OrbitState::from_elements(&scn.orbit.elements())),
                scn.epoch()?.jd_utc(),
                scn.clock.period_s / scn.clock.steps_per_tick() as f64,
                &scn.environment,
            ),
            att,
            gyro: Gyro::new(&scn.gyro)?,
            star_tracker: StarTracker::new(&scn.star_tracker)?,
            telescope: Telescope::new(&scn.telescope, &scn.sensing_budget, rate_hz)?,
            star_n: scn.target.direction_n(),
            rng: [streams::GYRO, streams::STAR_TRACKER, streams::TELESCOPE, streams::TELESCOPE_OUTLIERS]
                .map(|s| trial_rng(scn.seed, s)),
            tick: 0,
            period_s: scn.clock.period_s,
            steps_per_tick: scn.clock.steps_per_tick(),
            star_tracker_mount: mounts.star_tracker_misalignment,
            telescope_mount: mounts.telescope_misalignment,
            held: ActuatorCommand::default(),
            held_applied_b_nm: Vector3::zeros(),
            wheels,
            inertia_inv,
            report: ActuatorReport::default(),
            exposure_mean_t: initial_means.0,
            rate_mean_b_rad_s: initial_means.1,
            gyro_integrating: scn.gyro.integrating,
            sc,
        })
    }

    /// The current tick.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Simulation time of the current tick, ns.
    pub fn t_ns(&self) -> u64 {
        (self.tick as f64 * self.period_s * 1e9).round() as u64
    }

    fn disturbance(&self, q_bn: &UnitQuaternion<f64>) -> Vector3<f64> {
        total_torque_b_nm(&self.sc, &self.env.inputs(q_bn)).total()
    }

    /// Plant steps per control period.
    pub fn steps_per_tick(&self) -> usize {
        self.steps_per_tick
    }

    /// The guide star's direction in the telescope's true frame.
    fn star_in_telescope(&self, q_bn: &UnitQuaternion<f64>) -> Vector3<f64> {
        (q_bn * self.telescope_mount).inverse_transform_vector(&self.star_n)
    }

    /// True line-of-sight error of the telescope's true boresight (+x of
    /// its mounted frame), squared, rad².
    fn los_err_sq(&self, q_bn: &UnitQuaternion<f64>) -> f64 {
        let s_t = self.star_in_telescope(q_bn);
        s_t.y.hypot(s_t.z).atan2(s_t.x).powi(2)
    }

    /// The true geomagnetic field at the spacecraft now, body frame, T
    /// (reaction wheels only: the field the magnetometer reads).
    pub fn field_b_t(&self) -> Option<Vector3<f64>> {
        self.wheels.as_ref().map(|w| w.field_b_t(&self.env, &self.att.q_bn))
    }

    /// Total angular momentum of body plus rotors now, inertial frame,
    /// N·m·s (reaction wheels only).
    pub fn total_momentum_n(&self) -> Option<Vector3<f64>> {
        self.wheels.as_ref().map(|w| w.total_momentum_n(&self.att))
    }

    /// The true attitude and body rate now.
    pub fn attitude(&self) -> &AttitudeState {
        &self.att
    }

    /// Move to tick k+1: the previous command acts for `switch_steps` plant
    /// steps after t_k (clamped to the period), then `command` for the rest
    /// of [t_k, t_k+1). Returns the body torque the actuator produced after
    /// the switch and what happened in the interval: the ideal torquer's
    /// saturated command; with reaction wheels, the mean over the steps
    /// after the switch (over the whole interval if the switch falls at its
    /// end) of the wheels' reaction torque plus the magnetorquers' m × B
    /// ([`wheels::WheelStep`]).
    pub fn advance(&mut self, command: &ActuatorCommand, switch_steps: usize) -> (Vector3<f64>, Interval) {
        let n = self.steps_per_tick;
        let switch_steps = switch_steps.min(n);
        let h = self.period_s / n as f64;
        let mut sums = interval::IntervalSums::start(self);
        let mut wheel_saturated = false;
        let applied = if let Some(mut w) = self.wheels.take() {
            let (mut after, mut all) = (Vector3::zeros(), Vector3::zeros());
            for i in 0..n {
                let c = if i < switch_steps { self.held } else { *command };
                let b_b_t = w.field_b_t(&self.env, &self.att.q_bn);
                let dist = self.disturbance(&self.att.q_bn);
                let step = w.step(&mut self.att, &c, &dist, &b_b_t);
                wheel_saturated |= step.saturated;
                all += step.actuator_b_nm;
                if i >= switch_steps {
                    after += step.actuator_b_nm;
                }
                self.env.step();
                sums.add_step(self, i + 1 == n);
            }
            self.wheels = Some(w);
            if switch_steps < n {
                after / (n - switch_steps) as f64
            } else {
                all / n as f64
            }
        } else {
            let applied = self.actuator.apply(&command.torque_b_nm);
            for i in 0..n {
                let u = if i < switch_steps { self.held_applied_b_nm } else { applied };
                let tau = u + self.disturbance(&self.att.q_bn);
                self.att = self.body.step(&self.att, &tau, h);
                self.env.step();
                sums.add_step(self, i + 1 == n);
            }
            self.held_applied_b_nm = applied;
            applied
        };
        self.exposure_mean_t = Some(sums.exposure / n as f64);
        self.rate_mean_b_rad_s = Some(sums.rate / n as f64);
        self.report = ActuatorReport {
            previous_b_nm: self.held.torque_b_nm,
            current_b_nm: command.torque_b_nm,
            switch_ns: (switch_steps as f64 * h * 1e9).round() as u64,
        };
        self.held = *command;
        self.tick += 1;
        let interval =
            Interval { switch_steps: switch_steps as u32, los_err_sq_mean_rad2: sums.los_sq / n as f64, wheel_saturated };
        (applied, interval)
    }
}
