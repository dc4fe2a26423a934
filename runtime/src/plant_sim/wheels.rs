//! The reaction-wheel side of the plant: the body with the TRUE wheel set
//! (imbalance phases from their own seeded stream), the wheel speeds and
//! angles as state, motor-torque noise on its own stream, the magnetorquers
//! in the tilted-dipole field, and the wheel sensors (tachometers,
//! magnetometer on its own stream).

use super::command::ActuatorCommand;
use super::streams;
use crate::scenario::Scenario;
use crate::seeds::trial_rng;
use finepoint_msgs::SensorSample;
use finepoint_plant::attitude::AttitudeState;
use finepoint_plant::environment::EnvironmentTrack;
use finepoint_plant::magnetic::{magnetic_torque_b_nm, DipoleField, Magnetorquer};
use finepoint_plant::validate::ConfigError;
use finepoint_plant::wheels::{WheelVector, WheeledBody, WheeledState};
use finepoint_sensors::magnetometer::Magnetometer;
use finepoint_sensors::tachometer::Tachometer;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;

/// What one plant step of the wheels did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct WheelStep {
    /// Body torque the actuators produced: the wheels' reaction to motor
    /// plus bearing friction torque, −Σ a_j (τ_m,j + τ_f,j), at the step's
    /// start, plus the magnetorquers' m × B, N·m.
    pub(super) actuator_b_nm: Vector3<f64>,
    /// A wheel hit its torque or its speed limit.
    pub(super) saturated: bool,
}

/// The wheels, magnetorquers and their sensors.
#[derive(Debug, Clone)]
pub(super) struct WheelPlant {
    body: WheeledBody,
    speed_rad_s: WheelVector,
    angle_rad: WheelVector,
    torquer: Option<Magnetorquer>,
    field: DipoleField,
    jd0: f64,
    noise_rng: ChaCha8Rng,
    magnetometer_rng: ChaCha8Rng,
    magnetometer: Magnetometer,
    tachometer: Tachometer,
}

impl WheelPlant {
    /// The wheels of `scn` (kind = "reaction_wheels") on a body of
    /// locked-rotor inertia `inertia_b_kg_m2`, stepped at `step_s`.
    pub(super) fn new(scn: &Scenario, inertia_b_kg_m2: Matrix3<f64>, step_s: f64) -> Result<Self, ConfigError> {
        let cfg = &scn.actuator.wheels;
        let set = cfg.build(&mut trial_rng(scn.seed, streams::WHEEL_PHASES)).map_err(|e| e.under("actuator.wheels"))?;
        let body = WheeledBody::new(inertia_b_kg_m2, set, step_s)?;
        let jd0 = scn.epoch()?.jd_utc();
        let torquer = match &scn.actuator.magnetorquer {
            Some(m) => Some(m.build().map_err(|e| e.under("actuator.magnetorquer"))?),
            None => None,
        };
        Ok(Self {
            body,
            speed_rad_s: cfg.initial_speeds_rad_s(),
            angle_rad: [0.0; 4],
            torquer,
            field: DipoleField::igrf14_at_jd(jd0)?,
            jd0,
            noise_rng: trial_rng(scn.seed, streams::WHEEL_NOISE),
            magnetometer_rng: trial_rng(scn.seed, streams::MAGNETOMETER),
            magnetometer: Magnetometer::new(&scn.magnetometer)?,
            tachometer: Tachometer::new(&scn.tachometer)?,
        })
    }

    /// The body's steady response to the imbalance loads now (used at the start
    /// (`WheelSet::imbalance_integrals_b` through the inverse inertia
    /// `inertia_inv`), the rate and the attitude rotation vector of the
    /// wheels' periodic jitter: added to the configured mean initial state,
    /// so the run starts inside the jitter instead of with a drift; and the
    /// part of the truth the filter's rigid-body states do not describe.
    pub(super) fn jitter(&self, inertia_inv: &Matrix3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (first, second) = self.body.set().imbalance_integrals_b(&self.speed_rad_s, &self.angle_rad);
        (inertia_inv * first, inertia_inv * second)
    }

    /// Number of wheels.
    pub(super) fn count(&self) -> usize {
        self.body.set().len()
    }

    /// True wheel speeds relative to the body, rad/s.
    pub(super) fn speed_rad_s(&self) -> WheelVector {
        self.speed_rad_s
    }

    /// The true geomagnetic field at the spacecraft now, body frame, T.
    pub(super) fn field_b_t(&self, env: &EnvironmentTrack, q_bn: &UnitQuaternion<f64>) -> Vector3<f64> {
        let jd = self.jd0 + env.t_s() / 86_400.0;
        q_bn.inverse_transform_vector(&self.field.field_eci_t(&env.state().r_eci_m, jd))
    }

    /// Relative wheel momentum Σ J_w Ω_j a_j, body frame, N·m·s.
    pub(super) fn momentum_b_nms(&self) -> Vector3<f64> {
        self.body.set().momentum_b_nms(&self.speed_rad_s)
    }

    /// The most loaded wheel's share of its capacity, max_j |Ω_j| / Ω_max
    /// (1: a wheel is at its speed limit and stores no more momentum along
    /// its axis; for the orthogonal set, the share of the momentum envelope
    /// along the momentum's direction).
    pub(super) fn momentum_fraction(&self) -> f64 {
        let lim = self.body.set().speed_limit_rad_s();
        self.speed_rad_s.iter().take(self.count()).fold(0.0, |m, w| f64::max(m, w.abs() / lim))
    }

    /// Total angular momentum, body plus rotors, inertial frame, N·m·s.
    pub(super) fn total_momentum_n(&self, att: &AttitudeState) -> Vector3<f64> {
        self.body.angular_momentum_n(&WheeledState { attitude: *att, speed_rad_s: self.speed_rad_s, angle_rad: self.angle_rad })
    }

    /// One plant step under `cmd` with the environmental torque
    /// `disturbance_b_nm` and the true field `b_b_t`; `att` is advanced.
    pub(super) fn step(
        &mut self,
        att: &mut AttitudeState,
        cmd: &ActuatorCommand,
        disturbance_b_nm: &Vector3<f64>,
        b_b_t: &Vector3<f64>,
    ) -> WheelStep {
        let m = self.torquer.map_or_else(Vector3::zeros, |t| t.apply(&cmd.dipole_b_am2));
        let tau_mag = magnetic_torque_b_nm(&m, b_b_t);
        let noise = self.body.set().draw_noise_nm(self.body.step_s(), &mut self.noise_rng);
        let s = WheeledState { attitude: *att, speed_rad_s: self.speed_rad_s, angle_rad: self.angle_rad };
        let (next, r) = self.body.step(&s, &cmd.wheel_torque_nm, &noise, &(disturbance_b_nm + tau_mag));
        *att = next.attitude;
        self.speed_rad_s = next.speed_rad_s;
        self.angle_rad = next.angle_rad;
        let mut reaction = Vector3::zeros();
        let mut saturated = false;
        for (j, w) in self.body.set().wheels().iter().enumerate() {
            reaction -= w.axis_b * (r.motor_torque_nm[j] + r.friction_nm[j]);
            saturated |= r.torque_limited[j] || r.speed_limited[j];
        }
        WheelStep { actuator_b_nm: reaction + tau_mag, saturated }
    }

    /// Fill the wheel sensors of `msg`: tachometers, wheel count and a
    /// magnetometer reading of `b_b_t`.
    pub(super) fn sample_into(&mut self, msg: &mut SensorSample, b_b_t: &Vector3<f64>) {
        msg.wheel_speed_rad_s = self.tachometer.read(&self.speed_rad_s);
        msg.wheel_count = self.count() as u32;
        msg.magnetometer_b_t = self.magnetometer.sample(b_b_t, &mut self.magnetometer_rng).into();
        msg.magnetometer_valid = 1;
    }
}
