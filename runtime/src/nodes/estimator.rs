//! The estimator node: SensorSample → MEKF step → Estimate. The filter is
//! built from the flight model (believed inertia, sensor specs), never from
//! the plant's truth; the torque it propagates with is the actuator's
//! report of the commands it executed.

use crate::scenario::{FlightModel, Scenario};
use finepoint_controller::wheels::wheel_momentum_b_nms;
use finepoint_estimator::{EstimatorError, Measurements, Mekf, SensorModel, TorqueInput};
use finepoint_msgs::{rejected, Estimate, SensorSample};
use finepoint_plant::constants::ARCSEC_RAD;
use finepoint_plant::frames::{quat_from_wxyz, quat_to_wxyz};
use finepoint_plant::validate::ConfigError;
use finepoint_sensors::gyro::Gyro;
use finepoint_sensors::star_tracker::StarTracker;
use finepoint_sensors::telescope::Telescope;
use nalgebra::Vector3;
use std::time::Instant;

/// What the flight estimator knows: the flight model's inertia and the sensor specs.
pub fn sensor_model(scn: &Scenario) -> Result<SensorModel, ConfigError> {
    sensor_model_of(scn, &scn.flight_model()?)
}

fn sensor_model_of(scn: &Scenario, flight: &FlightModel) -> Result<SensorModel, ConfigError> {
    let gyro = Gyro::new(&scn.gyro)?;
    let st = StarTracker::new(&scn.star_tracker)?;
    let tel = Telescope::new(&scn.telescope, &scn.sensing_budget, 1.0 / scn.clock.period_s)?;
    Ok(SensorModel {
        inertia_b_kg_m2: flight.inertia_b_kg_m2,
        gyro_sigma_v: gyro.sigma_v(),
        gyro_sigma_u: gyro.sigma_u(),
        star_tracker_cov_b: st.covariance_b(),
        telescope_sigma_rad: tel.sigma_rad(),
        guide_star_n: scn.target.direction_n(),
        gyro_integrating: scn.gyro.integrating,
        inertia_moment_sigma: scn.flight_model.inertia_uncertainty_pct / 100.0,
        inertia_axis_sigma_rad: scn.flight_model.inertia_uncertainty_deg.to_radians(),
        star_tracker_alignment_sigma_rad: scn.flight_model.star_tracker_alignment_sigma_arcsec * ARCSEC_RAD,
    })
}

/// With reaction wheels the filter's rate noise also carries the wheels'
/// white torque noise, as the flight model's wheel data gives it: the body
/// torque −Σ a_j n_j has the density ρ·√(Σ_j a_ji²) on body axis i, so the
/// angular acceleration has at most that over the smallest principal
/// moment, added in quadrature to `rate_noise_rad_s_per_rts` (the
/// unmodelled dynamics). Without it the filter was 4 orders
/// overconfident: the RW400 assumption of 1e-8 N·m/√Hz on the 4-wheel
/// pyramid gave NEES 1 489 and 1.93″ RMS against 0.32″ without noise.
fn with_wheel_noise(
    flight: &FlightModel,
    model: &SensorModel,
    mut cfg: finepoint_estimator::MekfConfig,
) -> finepoint_estimator::MekfConfig {
    let Some(set) = &flight.wheels else { return cfg };
    let rho = set.torque_noise_nm_rt_hz;
    if rho > 0.0 {
        let axes = set.spin_axes_b();
        let per_axis = (0..3).map(|i| axes.iter().map(|a| a[i] * a[i]).sum::<f64>().sqrt()).fold(0.0, f64::max);
        let j_min = model.inertia_b_kg_m2.symmetric_eigenvalues().min();
        let q = rho * per_axis / j_min;
        cfg.rate_noise_rad_s_per_rts = cfg.rate_noise_rad_s_per_rts.hypot(q);
    }
    cfg
}

/// The estimator node.
pub struct EstimatorNode {
    mekf: Mekf,
    /// The flight model's wheels (rotor inertia, spin axes) for the stored
    /// momentum from the tachometers; None with the ideal torquer.
    wheels: Option<(f64, Vec<Vector3<f64>>)>,
}

impl EstimatorNode {
    /// Build from a scenario.
    pub fn from_scenario(scn: &Scenario) -> Result<Self, EstimatorError> {
        let flight = scn.flight_model()?;
        let model = sensor_model_of(scn, &flight)?;
        let cfg = with_wheel_noise(&flight, &model, scn.estimator.clone());
        let wheels = flight.wheels.as_ref().map(|set| (set.inertia_kg_m2, set.spin_axes_b()));
        Ok(Self { mekf: Mekf::new(model, cfg, scn.clock.period_s)?, wheels })
    }

    /// The filter inside.
    pub fn filter(&self) -> &Mekf {
        &self.mekf
    }

    /// One tick, as a value (campaign direct calls, benches, tests).
    pub fn handle(&mut self, s: &SensorSample) -> Result<Estimate, EstimatorError> {
        let mut e = <Estimate as bytemuck::Zeroable>::zeroed();
        self.handle_into(s, &mut e)?;
        Ok(e)
    }

    /// One tick, written field by field into `out` — over iceoryx2 the
    /// loaned shared-memory sample, so the estimate is never built on the
    /// stack first (`run_node`). Every field is written; on an error `out`
    /// is partly written and must not be sent.
    pub fn handle_into(&mut self, s: &SensorSample, out: &mut Estimate) -> Result<(), EstimatorError> {
        let start = Instant::now();
        let m = Measurements {
            gyro_rad_s: Some(Vector3::from(s.gyro_rad_s)),
            star_tracker_q_bn: (s.star_tracker_valid != 0).then(|| quat_from_wxyz(s.star_tracker_q_bn)),
            telescope_los_rad: (s.telescope_valid != 0).then_some(s.telescope_los_rad),
            commanded_torque: TorqueInput {
                previous_b_nm: Vector3::from(s.command_previous_b_nm),
                current_b_nm: Vector3::from(s.command_current_b_nm),
                switch_s: s.command_switch_ns as f64 * 1e-9,
            },
        };
        if let Some((j_w, axes)) = self.wheels.as_ref().filter(|_| s.wheel_count > 0) {
            let n = (s.wheel_count as usize).min(axes.len());
            self.mekf.set_wheel_momentum(wheel_momentum_b_nms(*j_w, &axes[..n], &s.wheel_speed_rad_s[..n]));
        }
        let x = *self.mekf.step(&m)?;
        let flags = self.mekf.last_rejected();
        out.rejected =
            if flags.telescope { rejected::TELESCOPE } else { 0 } | if flags.star_tracker { rejected::STAR_TRACKER } else { 0 };
        let e = self.mekf.torque_effectiveness();
        for i in 0..3 {
            for j in 0..3 {
                out.torque_effectiveness[3 * i + j] = e[(i, j)];
            }
        }
        let p = self.mekf.covariance();
        out.star_tracker_alignment_rad = x.star_tracker_alignment.scaled_axis().into();
        for i in 0..3 {
            out.star_tracker_alignment_sigma_rad[i] = p[(finepoint_estimator::ALIGN + i, finepoint_estimator::ALIGN + i)].sqrt();
        }
        for i in 0..15 {
            for j in 0..15 {
                out.covariance[15 * i + j] = p[(i, j)];
            }
        }
        out.tick = s.tick;
        out.t_ns = s.t_ns;
        out.valid = u32::from(self.mekf.is_initialised());
        out.q_bn = quat_to_wxyz(&x.q_bn);
        out.omega_b_rad_s = x.omega_b_rad_s.into();
        out.gyro_bias_rad_s = x.gyro_bias_rad_s.into();
        out.torque_b_nm = x.torque_b_nm.into();
        out.torque_rate_b_nm_s = x.torque_rate_b_nm_s.into();
        out.actuator_command_b_nm = s.command_current_b_nm;
        out.wheel_speed_rad_s = s.wheel_speed_rad_s;
        out.wheel_count = s.wheel_count;
        out.magnetic_field_b_t = s.magnetometer_b_t;
        out.magnetic_field_valid = s.magnetometer_valid;
        out.received_mono_ns = 0;
        out.publish_mono_ns = 0;
        out.compute_ns = start.elapsed().as_nanos() as u64;
        Ok(())
    }
}
