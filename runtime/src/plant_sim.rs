//! The truth side of a run, owned by the scheduler: orbit, environment,
//! attitude dynamics, actuator and sensors, stepped on the simulation clock.
//! Each random stream (gyro, star tracker, telescope) has its own generator
//! derived from the scenario seed.

use crate::scenario::Scenario;
use crate::seeds::trial_rng;
use finepoint_msgs::SensorSample;
use finepoint_plant::actuator::TorqueActuator;
use finepoint_plant::attitude::{AttitudeState, RigidBody};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::disturbances::{total_torque_b_nm, DisturbanceInputs};
use finepoint_plant::frames::{quat_from_rotation_vector, quat_to_wxyz};
use finepoint_plant::orbit::{OrbitPropagator, OrbitState};
use finepoint_plant::spacecraft::Spacecraft;
use finepoint_plant::validate::ConfigError;
use finepoint_sensors::gyro::Gyro;
use finepoint_sensors::star_tracker::StarTracker;
use finepoint_sensors::telescope::Telescope;
use nalgebra::{UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;

/// Random stream indices under the scenario seed.
pub mod streams {
    /// Gyro noise.
    pub const GYRO: u64 = 1;
    /// Star tracker noise.
    pub const STAR_TRACKER: u64 = 2;
    /// Telescope noise.
    pub const TELESCOPE: u64 = 3;
}

/// The true state at a sample instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// True attitude.
    pub q_bn: UnitQuaternion<f64>,
    /// True body rate, rad/s.
    pub omega_b_rad_s: Vector3<f64>,
    /// Gyro bias seen by this sample (mean over the sample interval), rad/s.
    pub gyro_bias_rad_s: Vector3<f64>,
    /// Environmental disturbance torque at the sample instant, N·m.
    pub disturbance_b_nm: Vector3<f64>,
}

/// The simulated spacecraft and its sensors.
pub struct PlantSim {
    sc: Spacecraft,
    body: RigidBody,
    actuator: TorqueActuator,
    orbit: OrbitPropagator,
    jd0: f64,
    att: AttitudeState,
    gyro: Gyro,
    star_tracker: StarTracker,
    telescope: Telescope,
    star_n: Vector3<f64>,
    rng: [ChaCha8Rng; 3],
    tick: u64,
    period_s: f64,
    steps_per_tick: usize,
    last_applied: Vector3<f64>,
}

impl PlantSim {
    /// Build the truth side of `scn` (already validated).
    pub fn new(scn: &Scenario) -> Result<Self, ConfigError> {
        let sc = scn.spacecraft.build()?;
        let body = RigidBody::new(sc.inertia_b_kg_m2)
            .map_err(|e| ConfigError::new("spacecraft.inertia_diag_kg_m2", e, "positive definite"))?;
        let q_target = scn.target.attitude();
        let a = scn.initial.attitude_error_arcsec;
        let w = scn.initial.rate_arcsec_s;
        let att = AttitudeState {
            q_bn: q_target * quat_from_rotation_vector(&(Vector3::from(a) * ARCSEC_RAD)),
            omega_b_rad_s: Vector3::from(w) * ARCSEC_RAD,
        };
        let rate_hz = 1.0 / scn.clock.period_s;
        Ok(Self {
            body,
            actuator: TorqueActuator::new(scn.actuator.torque_limit_nm).map_err(|e| e.under("actuator"))?,
            orbit: OrbitPropagator::new(OrbitState::from_elements(&scn.orbit.elements())),
            jd0: scn.epoch()?.jd_utc(),
            att,
            gyro: Gyro::new(&scn.gyro)?,
            star_tracker: StarTracker::new(&scn.star_tracker)?,
            telescope: Telescope::new(&scn.telescope, &scn.sensing_budget, rate_hz)?,
            star_n: scn.target.direction_n(),
            rng: [streams::GYRO, streams::STAR_TRACKER, streams::TELESCOPE].map(|s| trial_rng(scn.seed, s)),
            tick: 0,
            period_s: scn.clock.period_s,
            steps_per_tick: (scn.clock.period_s / scn.clock.plant_step_s).round() as usize,
            last_applied: Vector3::zeros(),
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

    fn elapsed_s(&self) -> f64 {
        self.orbit.t_s()
    }

    fn disturbance(&self, q_bn: &UnitQuaternion<f64>) -> Vector3<f64> {
        let jd = self.jd0 + self.elapsed_s() / 86_400.0;
        total_torque_b_nm(&self.sc, &DisturbanceInputs::at(self.orbit.state(), jd, q_bn)).total()
    }

    /// Sample every sensor at the current instant; returns the message and the truth.
    pub fn sample(&mut self) -> (SensorSample, Truth) {
        let bias_before = self.gyro.bias_rad_s();
        let gyro = self.gyro.sample(&self.att.omega_b_rad_s, self.period_s, &mut self.rng[0]);
        let truth = Truth {
            q_bn: self.att.q_bn,
            omega_b_rad_s: self.att.omega_b_rad_s,
            gyro_bias_rad_s: 0.5 * (bias_before + self.gyro.bias_rad_s()),
            disturbance_b_nm: self.disturbance(&self.att.q_bn),
        };
        let st = self.star_tracker.sample(&self.att.q_bn, &mut self.rng[1]);
        let tel = self.telescope.sample(&self.att.q_bn, &self.star_n, &mut self.rng[2]);
        let msg = SensorSample {
            tick: self.tick,
            t_ns: self.t_ns(),
            gyro_rad_s: gyro.into(),
            star_tracker_q_bn: quat_to_wxyz(&st),
            telescope_los_rad: tel.los_rad,
            telescope_valid: u32::from(tel.valid),
            star_tracker_valid: 1,
            applied_torque_b_nm: self.last_applied.into(),
            publish_mono_ns: 0,
        };
        (msg, truth)
    }

    /// Apply `command_b_nm` (saturated) over [t_k, t_k+1) and move to tick k+1.
    /// Returns the torque actually applied.
    pub fn advance(&mut self, command_b_nm: &Vector3<f64>) -> Vector3<f64> {
        let applied = self.actuator.apply(command_b_nm);
        let h = self.period_s / self.steps_per_tick as f64;
        for _ in 0..self.steps_per_tick {
            let tau = applied + self.disturbance(&self.att.q_bn);
            self.att = self.body.step(&self.att, &tau, h);
            self.orbit.step(h);
        }
        self.last_applied = applied;
        self.tick += 1;
        applied
    }
}
