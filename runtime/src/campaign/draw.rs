//! One trial's draws: its seed, orbit and epoch, true mass properties and
//! initial error, all from the trial's own generator (campaign seed, global
//! trial index), applied to its level's scenario. The flight model is not
//! touched: `[spacecraft]` stays nominal and the truth goes to
//! `[true_spacecraft]`.

use super::plan::Plan;
use crate::scenario::{OrbitConfig, Scenario};
use crate::seeds::trial_rng;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The values a trial ran with (dispersed or not), as trials.jsonl lists them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dispersed {
    /// Start epoch, UTC.
    pub epoch: String,
    /// Orbit at the epoch.
    pub orbit: OrbitConfig,
    /// True inertia, body frame, kg·m², row by row (null if `[spacecraft]` is invalid).
    pub inertia_kg_m2: Option<[[f64; 3]; 3]>,
    /// True centre of mass relative to the geometric centre, m.
    pub cg_offset_m: Option<[f64; 3]>,
    /// Initial attitude error, arcsec per axis.
    pub initial_attitude_error_arcsec: [f64; 3],
    /// Initial body rate, arcsec/s per axis.
    pub initial_rate_arcsec_s: [f64; 3],
}

/// The UTC calendar instant of a Julian date, to the nearest second
/// (Meeus, *Astronomical Algorithms*, ch. 7, Gregorian calendar).
pub fn epoch_string(jd_utc: f64) -> String {
    let total_s = ((jd_utc + 0.5) * 86_400.0).round() as i64;
    let (z, sod) = (total_s.div_euclid(86_400), total_s.rem_euclid(86_400));
    let alpha = ((z as f64 - 1_867_216.25) / 36_524.25).floor() as i64;
    let a = z + 1 + alpha - alpha.div_euclid(4);
    let b = a + 1524;
    let c = ((b as f64 - 122.1) / 365.25).floor() as i64;
    let d = (365.25 * c as f64).floor() as i64;
    let e = ((b - d) as f64 / 30.6001).floor() as i64;
    let day = b - d - (30.6001 * e as f64).floor() as i64;
    let month = if e < 14 { e - 1 } else { e - 13 };
    let year = if month > 2 { c - 4716 } else { c - 4715 };
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", sod / 3600, sod % 3600 / 60, sod % 60)
}

fn normal3(rng: &mut impl Rng, sigma: f64) -> [f64; 3] {
    [0; 3].map(|_| {
        let n: f64 = StandardNormal.sample(rng);
        sigma * n
    })
}

/// The first draws of trial `index`: its seed, then its orbit and epoch
/// (the level's when the orbit is not dispersed). Cheap — a few numbers —
/// so a plan can look at every trial's orbit before running any.
pub struct WorldDraw {
    /// The trial's generator, after these draws.
    pub rng: rand_chacha::ChaCha8Rng,
    /// The trial's scenario seed.
    pub seed: u64,
    /// Start epoch, UTC.
    pub epoch: String,
    /// Orbit at the epoch.
    pub orbit: OrbitConfig,
}

/// Draw trial `index`'s seed, orbit and epoch over `level`.
pub fn draw_world(plan: &Plan, level: &Scenario, index: u64) -> WorldDraw {
    let mut rng = trial_rng(plan.file.seed, index);
    // 63 bits: a TOML integer is a signed 64-bit one, and the trial's
    // scenario (with this seed) is written as TOML into its log header and
    // resolved.toml; a seed above i64::MAX made `--trial K --record` fail.
    let seed = rng.random::<u64>() >> 1;
    let (mut epoch, mut orbit) = (level.epoch.clone(), level.orbit.clone());
    if let Some(d) = &plan.orbit {
        let (el, e) = d.sample(&mut rng);
        epoch = epoch_string(e.jd_utc());
        orbit = OrbitConfig {
            semi_major_axis_km: el.semi_major_axis_m / 1e3,
            eccentricity: el.eccentricity,
            inclination_deg: el.inclination_rad.to_degrees(),
            raan_deg: el.raan_rad.to_degrees(),
            arg_perigee_deg: el.arg_perigee_rad.to_degrees(),
            mean_anomaly_deg: el.mean_anomaly_rad.to_degrees(),
        };
    }
    WorldDraw { rng, seed, epoch, orbit }
}

/// Draw trial `index` on top of its level's scenario `level`: returns the
/// trial's scenario (not yet validated) and what it ran with. Both campaign
/// kinds draw through here, so trial `index` of a spectrum campaign and of
/// a closed-loop campaign with the same seed and dispersions fly the same
/// orbit, epoch, inertia and centre of mass.
pub fn draw_trial(plan: &Plan, level: &Scenario, index: u64) -> (Scenario, Dispersed) {
    let WorldDraw { mut rng, seed, epoch, orbit } = draw_world(plan, level, index);
    let mut scn = level.clone();
    (scn.seed, scn.epoch, scn.orbit) = (seed, epoch, orbit);
    if let (Some(d), Ok(mut nominal)) = (&plan.inertia, level.spacecraft.build()) {
        // PHYSICS.md: the centre of mass sits `cg_offset_m` from the
        // geometric centre in a random direction — it replaces the
        // scenario's offset rather than adding to it.
        nominal.cg_offset_b_m = nalgebra::Vector3::zeros();
        let truth = d.sample(&nominal, &mut rng);
        let j = truth.inertia_b_kg_m2;
        scn.true_spacecraft.inertia_kg_m2 = Some([0, 1, 2].map(|i| [j[(i, 0)], j[(i, 1)], j[(i, 2)]]));
        scn.true_spacecraft.cg_offset_m = Some(truth.cg_offset_b_m.into());
    }
    if let Some(i) = &plan.file.initial {
        scn.initial.attitude_error_arcsec = normal3(&mut rng, i.attitude_sigma_arcsec);
        scn.initial.rate_arcsec_s = normal3(&mut rng, i.rate_sigma_arcsec_s);
    }
    scn.name = format!("{}-trial-{index}", plan.file.name);
    let nominal = level.spacecraft.build().ok();
    let dispersed = Dispersed {
        epoch: scn.epoch.clone(),
        orbit: scn.orbit.clone(),
        inertia_kg_m2: scn
            .true_spacecraft
            .inertia_kg_m2
            .or_else(|| nominal.as_ref().map(|t| [0, 1, 2].map(|i| [0, 1, 2].map(|k| t.inertia_b_kg_m2[(i, k)])))),
        cg_offset_m: scn.true_spacecraft.cg_offset_m.or_else(|| nominal.as_ref().map(|t| t.cg_offset_b_m.into())),
        initial_attitude_error_arcsec: scn.initial.attitude_error_arcsec,
        initial_rate_arcsec_s: scn.initial.rate_arcsec_s,
    };
    (scn, dispersed)
}

#[cfg(test)]
mod tests {
    use super::epoch_string;
    use finepoint_plant::time::Epoch;

    #[test]
    fn julian_dates_print_as_their_calendar_instants() {
        // J2000.0 is JD 2451545.0 = 2000-01-01T12:00:00Z (IAU definition);
        // Meeus's example 7.a: 1957-10-04.81 = JD 2436116.31.
        assert_eq!(epoch_string(2_451_545.0), "2000-01-01T12:00:00Z");
        assert_eq!(epoch_string(2_436_116.31), "1957-10-04T19:26:24Z");
        for jd in [2_456_658.5, 2_457_000.123_456, 2_458_118.5, 2_457_447.75] {
            let back = Epoch::parse(&epoch_string(jd)).unwrap().jd_utc();
            assert!((back - jd).abs() * 86_400.0 <= 0.5 + 1e-3, "{jd} → {} → {back}", epoch_string(jd));
        }
    }
}
