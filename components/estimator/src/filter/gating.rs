//! The gated fusion of the star tracker and the telescope: the χ² gate,
//! the slow-drift window (module `drift`), the disturbance-jump hypothesis
//! (module `jump`), the acquisition window's widened gate and the lock-out
//! recovery.

use super::{Mekf, Source};
use crate::drift::innovation_d2;
use crate::jump::smallest_jump_scale;
use crate::model::N;
use crate::update::{fuse_gated, Fused, Row};
use nalgebra::SMatrix;

impl Mekf {
    /// Fuse a star-tracker or telescope measurement through its χ² gate,
    /// then, if it failed, through the same gate under the disturbance-jump
    /// hypothesis (module `jump`), with the lock-out recovery (after `gate_recovery_after` rejections in
    /// a row the next sample is fused anyway), and count and flag the outcome.
    pub(super) fn fuse_gated_sensor(&mut self, source: Source, dx: &mut SMatrix<f64, N, 1>, row: &Row) -> Option<Fused> {
        let telescope = source == Source::Telescope;
        let (gate_d2, i) = if telescope { (self.gates.telescope_d2, 1) } else { (self.gates.star_tracker_d2, 0) };
        let acquiring = telescope && self.in_acquisition_window();
        if acquiring {
            self.drift.clear();
        } else if telescope && self.cfg.disturbance_jump_nm > 0.0 {
            // A slow drift of the torque model shows in the window first;
            // an outlier counts no more than a sample at the gate.
            if self.drift.push(innovation_d2(&self.p, dx, row)?.min(gate_d2)) {
                // The smallest jump that brings this sample to its mean d²
                // (2, two angles), at most the configured one.
                let scale = smallest_jump_scale(&self.p, &self.jump_cov, dx, row, 2.0, 1.0).unwrap_or(1.0);
                self.p += self.jump_cov * scale;
                self.rejections.drifts += 1;
            }
        }
        let mut fused =
            if acquiring { self.fuse_acquiring(dx, row, gate_d2)? } else { fuse_gated(&mut self.p, dx, row, gate_d2)? };
        if fused == Fused::Rejected && self.cfg.disturbance_jump_nm > 0.0 {
            // Outlier or a torque step? The smallest step that explains the
            // sample, up to disturbance_jump_nm (module `jump`).
            if let Some(scale) = smallest_jump_scale(&self.p, &self.jump_cov, dx, row, gate_d2, 1.0) {
                self.p += self.jump_cov * scale;
                fused = fuse_gated(&mut self.p, dx, row, f64::INFINITY)?;
                self.rejections.jumps += 1;
            }
        }
        let recover = self.cfg.gate_recovery_after;
        let recovered = fused == Fused::Rejected && recover > 0 && self.consecutive_rejections[i] >= recover;
        if recovered {
            fused = fuse_gated(&mut self.p, dx, row, f64::INFINITY)?;
            self.rejections.recovered += 1;
        }
        let rejected = fused == Fused::Rejected;
        self.consecutive_rejections[i] = if rejected { self.consecutive_rejections[i] + 1 } else { 0 };
        let (count, flag, flag_recovered) = if telescope {
            (&mut self.rejections.telescope, &mut self.last_rejected.telescope, &mut self.last_rejected.telescope_recovered)
        } else {
            (
                &mut self.rejections.star_tracker,
                &mut self.last_rejected.star_tracker,
                &mut self.last_rejected.star_tracker_recovered,
            )
        };
        *count += u64::from(rejected);
        *flag = rejected;
        *flag_recovered = recovered;
        Some(fused)
    }

    /// The acquisition window's telescope gate: the χ² test is taken with
    /// `acquisition_gate_floor_arcsec` added in quadrature to the noise of
    /// each angle (on a trial copy), and a sample that passes it is fused
    /// with its own noise.
    fn fuse_acquiring(&mut self, dx: &mut SMatrix<f64, N, 1>, row: &Row, gate_d2: f64) -> Option<Fused> {
        let floor_rad = self.cfg.acquisition_gate_floor_arcsec * finepoint_plant::constants::ARCSEC_RAD;
        let mut wide = *row;
        for i in 0..2 {
            wide.r[(i, i)] += floor_rad * floor_rad;
        }
        let (mut p_trial, mut dx_trial) = (self.p, *dx);
        match fuse_gated(&mut p_trial, &mut dx_trial, &wide, gate_d2)? {
            Fused::Rejected => Some(Fused::Rejected),
            Fused::Accepted => fuse_gated(&mut self.p, dx, row, f64::INFINITY),
        }
    }
}
