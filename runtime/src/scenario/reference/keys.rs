//! The scenario reference's tables: every key with its unit, one-line doc
//! and presence ([`KEYS`]), and the section → type map ([`SECTIONS`]).

/// Whether a key must be written, has a default, or may be absent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Presence {
    /// Must be in every scenario; the value is the example `--defaults` prints.
    Required(&'static str),
    /// Has a default (what `--defaults` prints).
    Default,
    /// May be absent (then as the doc says); the value is an example.
    Optional(&'static str),
    /// Only in another variant of its table; the value is that whole table,
    /// as a TOML value.
    Variant(&'static str),
}

/// One scenario key.
#[derive(Debug, Clone, Copy)]
pub struct KeyDoc {
    /// Dotted key, `clock.period_s`.
    pub key: &'static str,
    /// Unit ("" for none).
    pub unit: &'static str,
    /// One line on what it is.
    pub doc: &'static str,
    /// Required, defaulted or optional.
    pub presence: Presence,
}

const fn k(key: &'static str, unit: &'static str, doc: &'static str) -> KeyDoc {
    KeyDoc { key, unit, doc, presence: Presence::Default }
}

const fn req(key: &'static str, unit: &'static str, doc: &'static str, example: &'static str) -> KeyDoc {
    KeyDoc { key, unit, doc, presence: Presence::Required(example) }
}

const fn opt(key: &'static str, unit: &'static str, doc: &'static str, example: &'static str) -> KeyDoc {
    KeyDoc { key, unit, doc, presence: Presence::Optional(example) }
}

const BUDGET_NOISE: &str = "{ kind = \"budget\", aperture_mm = 85.0, mag_v = 11.0 }";

/// Every key a scenario file may hold, in the order `--defaults` prints them.
pub const KEYS: &[KeyDoc] = &[
    req("name", "", "short name, used in reports and as the default output directory", "\"my-scenario\""),
    k("description", "", "one line on what the scenario is for"),
    k("seed", "", "seed of every random stream of the run (noise, outliers)"),
    k("overrides", "", "the `--set` overrides the scenario was resolved with (written by finepoint; recorded, not applied again)"),
    req("epoch", "UTC", "start epoch, YYYY-MM-DDTHH:MM:SSZ (sets the Sun and the atmosphere)", "\"2020-05-01T01:00:00Z\""),
    k("clock.duration_s", "s", "run length"),
    k("clock.period_s", "s", "control period (one tick); the telescope's sample rate is 1/period"),
    k("clock.plant_step_s", "s", "plant integration step; must divide the period"),
    req("orbit.semi_major_axis_km", "km", "semi-major axis (Earth radius 6378.136 km + altitude)", "6795.0"),
    k("orbit.eccentricity", "", "eccentricity"),
    req("orbit.inclination_deg", "°", "inclination", "51.6"),
    k("orbit.raan_deg", "°", "right ascension of the ascending node"),
    k("orbit.arg_perigee_deg", "°", "argument of perigee"),
    k("orbit.mean_anomaly_deg", "°", "mean anomaly at the epoch"),
    k("target.ra_deg", "°", "right ascension of the target (the guide star); the boresight +x points at it"),
    k("target.dec_deg", "°", "declination of the target"),
    k("target.roll_deg", "°", "roll about the boresight"),
    k("initial.attitude_error_arcsec", "″", "initial attitude error, rotation vector in the body frame, per axis"),
    k("initial.rate_arcsec_s", "″/s", "initial body rate, per axis"),
    k("spacecraft.size_m", "m", "box edge lengths along body x, y, z"),
    k("spacecraft.mass_kg", "kg", "mass"),
    opt("spacecraft.inertia_diag_kg_m2", "kg·m²", "principal moments (absent: the uniform box of size_m and mass_kg)", "[0.042, 0.083, 0.108]"),
    k("spacecraft.cg_offset_m", "m", "centre of mass relative to the geometric centre, body frame (makes drag and solar torques)"),
    k("spacecraft.specular", "", "specular reflectance fraction (the three fractions sum to 1)"),
    k("spacecraft.diffuse", "", "diffuse reflectance fraction"),
    k("spacecraft.absorbed", "", "absorbed fraction"),
    k("spacecraft.drag_coefficient", "", "drag coefficient Cd"),
    opt("true_spacecraft.inertia_kg_m2", "kg·m²", "true inertia the plant simulates, row by row (absent: [spacecraft]'s)", "[[0.05, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.1]]"),
    opt("true_spacecraft.cg_offset_m", "m", "true centre of mass (absent: [spacecraft] cg_offset_m)", "[0.01, 0.0, 0.0]"),
    opt("actuator.torque_limit_nm", "N·m", "ideal torquer only (refused with reaction wheels, whose limits are actuator.wheels.torque_limit_nm): per-axis torque it can apply, the plant clips to it (absent: 2e-3); the controller's limit is flight_model.torque_limit_nm, which defaults to this", "0.002"),
    k("actuator.kind", "", "\"ideal\" (a body torquer, the study's choice) or \"reaction_wheels\" ([actuator.wheels], optionally [actuator.magnetorquer]; needs clock.plant_step_s that resolves the fastest wheel)"),
    opt("actuator.wheels.layout", "", "reaction wheels: \"orthogonal\" (3 wheels on body x, y, z) or \"pyramid\" (4 wheels about body +z) (absent: orthogonal)", "\"pyramid\""),
    opt("actuator.wheels.cant_deg", "°", "pyramid only: angle of each spin axis from body +z (absent: 54.7356, equal capacity per axis)", "54.7356"),
    opt("actuator.wheels.inertia_kg_m2", "kg·m²", "rotor inertia about its spin axis (absent: 9.549e-5, RW400 50 mN·m·s at 5000 rpm); set it with torque_limit_nm and speed_limit_rpm for another wheel (finepoint_plant::wheels::scaled_defaults)", "9.549e-5"),
    opt("actuator.wheels.torque_limit_nm", "N·m", "motor torque limit per wheel (absent: 8e-3, RW400); with inertia_kg_m2 and speed_limit_rpm it sets the wheel's size, which the absent friction, LSB, noise and imbalance scale with", "0.008"),
    opt("actuator.wheels.speed_limit_rpm", "rpm", "speed limit relative to the body (absent: 5000, RW400); sets the largest plant step, 60/(10·rpm) s", "5000.0"),
    opt("actuator.wheels.viscous_nm_s_rad", "N·m·s/rad", "viscous bearing friction c_v (absent: 1e-7 for the RW400, else scaled: × (τ_max/8 mN·m)(5000 rpm/Ω_max))", "1e-7"),
    opt("actuator.wheels.coulomb_nm", "N·m", "Coulomb bearing friction τ_c (absent: 2e-5 for the RW400, else scaled: × τ_max/8 mN·m)", "2e-5"),
    opt("actuator.wheels.coulomb_smoothing_rad_s", "rad/s", "speed of the Coulomb smoothing τ_c·tanh(Ω/Ω_s) (absent: 1)", "1.0"),
    opt("actuator.wheels.torque_lsb_nm", "N·m", "torque-command quantum, 0 none (absent: 2.441e-7 for the RW400: 16 bits over ±torque_limit_nm, 2·τ_max/65536)", "2.441e-7"),
    opt("actuator.wheels.torque_noise_nm_rt_hz", "N·m/√Hz", "white motor-torque noise density, 0 none (absent: 1e-8 for the RW400, an assumption: current-loop noise; else scaled: × τ_max/8 mN·m)", "1e-8"),
    opt("actuator.wheels.static_imbalance_kg_m", "kg·m", "static imbalance U_s: force U_s·Ω² rotating with the wheel (absent: 5e-7 for the RW400, ISO 1940 G2.5; else scaled: × (J_w/9.549e-5)^0.6 (5000 rpm/Ω_max))", "5e-7"),
    opt("actuator.wheels.dynamic_imbalance_kg_m2", "kg·m²", "dynamic imbalance U_d: torque U_d·Ω² rotating with the wheel (absent: 5e-9 for the RW400, else scaled: × (J_w/9.549e-5)^0.8 (5000 rpm/Ω_max))", "5e-9"),
    opt("actuator.wheels.positions_m", "m", "wheel centres relative to the centre of mass, body frame, one per wheel (absent: 5 cm along each spin axis from 8 cm behind the centre of mass)", "[[-0.05, 0.0, 0.0], [-0.08, 0.05, 0.0], [-0.11, 0.0, 0.0], [-0.08, -0.05, 0.0]]"),
    opt("actuator.wheels.initial_speed_rpm", "rpm", "initial speeds relative to the body, one per wheel (absent: 0; keep them away from zero to avoid zero crossings)", "[1000.0, -1000.0, 1000.0, -1000.0]"),
    opt("actuator.magnetorquer.dipole_limit_am2", "A·m²", "reaction wheels only: magnetorquers along body x, y, z dump wheel momentum, per-axis dipole limit (absent section: no magnetorquers; [actuator.magnetorquer] alone: 0.4 each, GomSpace NanoTorque GST-600)", "[0.4, 0.4, 0.4]"),
    k("gyro.preset", "", "gyro grade: \"navigation\" or \"mems\" (sets the three values below unless given)"),
    opt("gyro.arw_deg_per_rthr", "°/√h", "angle random walk σ_v (absent: the preset's, 0.0035 navigation / 0.15 mems)", "0.0035"),
    opt("gyro.rrw_rad_per_s1p5", "rad/s^1.5", "rate random walk σ_u (absent: the preset's)", "3.16e-10"),
    opt("gyro.initial_bias_deg_per_h", "°/h", "initial bias per axis (absent: 0.1 navigation / 2 mems)", "[0.1, 0.1, 0.1]"),
    k("gyro.integrating", "", "true: each sample is the mean rate over the period (rate-integrating gyro; the estimator models it), false (default): the rate at the sample instant"),
    k("star_tracker.cross_sigma_arcsec", "″", "1σ noise about each axis across the boresight"),
    k("star_tracker.roll_sigma_arcsec", "″", "1σ noise about the boresight (roll)"),
    k("star_tracker.boresight_b", "", "boresight direction, body frame (normalised)"),
    k("telescope.fov_half_angle_deg", "°", "field of view half-angle; a star outside gives an invalid sample"),
    k("telescope.noise.kind", "", "\"direct\" (sigma_arcsec) or \"budget\" (aperture_mm and mag_v through [sensing_budget] at 1/clock.period_s)"),
    k("telescope.noise.sigma_arcsec", "″", "kind = \"direct\": per-axis 1σ line-of-sight noise"),
    KeyDoc { key: "telescope.noise.aperture_mm", unit: "mm", doc: "kind = \"budget\": aperture diameter", presence: Presence::Variant(BUDGET_NOISE) },
    KeyDoc { key: "telescope.noise.mag_v", unit: "mag", doc: "kind = \"budget\": guide-star V magnitude", presence: Presence::Variant(BUDGET_NOISE) },
    k("telescope.outlier_probability", "", "probability that a sample is an outlier"),
    k("telescope.outlier_arcsec", "″", "displacement of an outlier"),
    opt("magnetometer.noise_t", "T", "reaction wheels only: magnetometer 1σ white noise per axis (absent: 15e-9, PNI RM3100 at cycle count 200)", "1.5e-8"),
    opt("magnetometer.bias_t", "T", "reaction wheels only: magnetometer constant bias per body axis (absent: 0)", "[1e-7, 0.0, -1e-7]"),
    opt("tachometer.lsb_rpm", "rpm", "reaction wheels only: tachometer resolution, each speed rounded to it (absent: 0, exact)", "0.1"),
    k("sensing_budget.wavelength_nm", "nm", "central wavelength λ (nanometres)"),
    k("sensing_budget.bandwidth_angstrom", "Å", "passband"),
    k("sensing_budget.zero_point_ph_s_cm2_a", "photons/(s·cm²·Å)", "Johnson V zero-magnitude photon flux"),
    k("sensing_budget.throughput", "", "throughput × quantum efficiency"),
    k("sensing_budget.read_noise_e", "e⁻/pixel", "read noise"),
    k("sensing_budget.dark_current_e_s", "e⁻/(s·pixel)", "dark current"),
    k("sensing_budget.pixels_per_star", "pixels", "pixels per star image"),
    k("estimator.rate_noise_rad_s_per_rts", "rad/s/√s", "white angular-acceleration noise on the rate state"),
    k("estimator.torque_noise_nm_per_rts", "N·m/√s", "random-walk density of the torque state"),
    k("estimator.torque_rate_noise_nm_s_per_rts", "N·m/s/√s", "random-walk density of the torque rate"),
    k("estimator.initial_bias_sigma_deg_h", "°/h", "initial 1σ of the gyro bias (raise to ≈4 for the mems gyro)"),
    k("estimator.initial_torque_sigma_nm", "N·m", "initial 1σ of the external torque"),
    k("estimator.initial_torque_rate_sigma_nm_s", "N·m/s", "initial 1σ of the torque rate"),
    k("estimator.propagation_substeps", "", "RK4 sub-steps of the state propagation per period"),
    k("estimator.telescope_gate_probability", "", "χ² gate: probability that a good telescope sample passes, (0, 1]; 1 never rejects"),
    k("estimator.star_tracker_gate_probability", "", "χ² gate: probability that a good star-tracker sample passes, (0, 1]"),
    k("estimator.torque_model_uncertainty_pct", "%", "1σ relative error of the modelled acceleration of the commanded torque"),
    k("estimator.gate_recovery_after", "samples", "after this many rejections in a row a sensor's next sample is fused anyway (0 never)"),
    k("estimator.transition_linear_max_rate_rad_s", "rad/s", "below this estimated rate Φ and Q_d use their precomputed first-order expansion (0: Van Loan every period)"),
    k("estimator.acquisition_reset", "", "the first valid telescope sample (and the first after a loss) sets the line of sight from the telescope alone"),
    k("estimator.acquisition_reset_after_s", "s", "this long without a valid telescope sample makes the next one an acquisition again"),
    k("estimator.acquisition_window_s", "s", "after an acquisition the telescope gate is widened for this long"),
    k("estimator.acquisition_gate_floor_arcsec", "″", "how much the acquisition window widens the telescope gate, per angle"),
    k("estimator.disturbance_jump_nm", "N·m", "largest torque step the χ² gate may explain a failed sample with before rejecting it (0 off)"),
    k("estimator.disturbance_jump_ramp_s", "s", "ramp time of that step (its torque-rate part is the step over this)"),
    k("estimator.drift_window", "samples", "slow-drift test: telescope innovations summed over this many samples (0 = off)"),
    k("estimator.drift_probability", "", "slow-drift test: probability a consistent filter's window passes (χ² with 2 × drift_window degrees of freedom)"),
    k("controller.kind", "", "\"mpc\" (QP on clarabel) or \"lqr\" (infinite-horizon LQR, no QP; horizon, solver and max_iterations then unused)"),
    k("controller.horizon", "ticks", "MPC prediction horizon N, 10–100"),
    k("controller.attitude_ref_arcsec", "″", "Bryson reference of the attitude error across the boresight (body y, z): Q_θ = 1/θ_ref²"),
    k("controller.roll_ref_arcsec", "″", "Bryson reference of the roll error about the boresight (body x), which the telescope cannot see"),
    k("controller.rate_ref_arcsec_s", "″/s", "Bryson reference of the rate: Q_ω = 1/ω_ref²"),
    k("controller.torque_ref_nm", "N·m", "Bryson reference of the torque: R = 1/u_ref²"),
    k("controller.solver", "", "MPC QP solver: \"active_set\" (exact dual active set, the default) or clarabel at a preset: \"fast\" (= \"clarabel\"), \"accurate\", \"tight\""),
    k("controller.max_iterations", "", "MPC solver iteration cap"),
    k("controller.accept_almost_solved", "", "apply a QP clarabel calls AlmostSolved (false: use the LQR law, count a fallback)"),
    k("controller.exact_fast_path", "", "skip the QP when the unconstrained optimum meets every torque bound (it is then the QP's solution); counted in summary.json's mpc.fast_path_taken"),
    opt("controller.solve_time_limit_s", "s", "paced mode only (refused in lockstep, whose results must not depend on the machine): a cap on every solve; a solve's budget is the smaller of this and the time from its start to its command's deadline less timing.publish_margin_s, and a solve that reaches its budget falls back to LQR, counted in mpc.late_solve_fallbacks (absent: no cap; replay runs without a budget and compares the ticks before the first late fallback)", "0.0005"),
    k("controller.wheel_bias_speed_rpm", "rpm", "reaction wheels, 4-wheel pyramid only: the null-space law holds every wheel near ±this speed, away from zero"),
    k("controller.wheel_null_gain_per_s", "1/s", "reaction wheels, 4-wheel pyramid only: gain of the null-space speed law (changes no body torque)"),
    k("controller.wheel_null_torque_fraction", "", "reaction wheels, 4-wheel pyramid only: cap of the null-space torque per wheel, as a share of the wheel torque limit, [0, 0.5]"),
    k("controller.desaturation_gain_per_s", "1/s", "reaction wheels with [actuator.magnetorquer] only: gain k of the momentum-dumping law m = k (h_w × B̃)/|B̃|²"),
    opt("flight_model.inertia_kg_m2", "kg·m²", "inertia the flight software believes, row by row (absent: [spacecraft]'s)", "[[0.042, 0.0, 0.0], [0.0, 0.083, 0.0], [0.0, 0.0, 0.108]]"),
    opt("flight_model.torque_limit_nm", "N·m", "per-axis torque limit the controller plans with (absent: actuator.torque_limit_nm; with reaction wheels the box the wheel allocation can always reach)", "0.002"),
    k("flight_model.inertia_error_pct", "%", "1σ error of each believed principal moment"),
    k("flight_model.inertia_error_deg", "°", "1σ rotation of the believed principal frame, per axis"),
    k("flight_model.star_tracker_misalignment_arcsec", "″", "the star tracker's mounting error, unknown to the filter"),
    k("flight_model.telescope_misalignment_arcsec", "″", "the telescope's mounting error, unknown to the filter"),
    k("flight_model.inertia_uncertainty_pct", "%", "the designers' stated 1σ error of each principal moment: the estimator's prior on its inertia-knowledge states"),
    k("flight_model.star_tracker_alignment_sigma_arcsec", "″", "the designers' stated 1σ per axis of the star tracker's alignment to the telescope: the estimator's prior on its alignment states"),
    k("flight_model.inertia_uncertainty_deg", "°", "the designers' stated 1σ rotation of the principal frame per axis (the unknown products of inertia)"),
    k("timing.deadline_fraction", "", "paced mode: the command is due this fraction of the period after release"),
    k("timing.compute_delay_s", "s", "simulated computational delay: a command takes effect this long after its tick"),
    k("timing.apply_command", "", "\"after_delay\" or \"at_arrival\" (paced: at the command's measured arrival)"),
    k("timing.controller_delay_s", "s", "test knob: wall-clock delay the controller adds"),
    k("timing.controller_delay_every", "ticks", "apply controller_delay_s only on ticks divisible by this"),
    opt("timing.controller_exit_at_tick", "tick", "test knob: the controller process exits at this tick (ipc only)", "100"),
    opt("timing.controller_nan_at_tick", "tick", "test knob: the command of this tick carries a NaN torque", "100"),
    k("timing.peer_timeout_s", "s", "wall-clock time a peer may stay silent before the run fails"),
    k("timing.max_consecutive_misses", "ticks", "paced mode: the run fails after this many deadline misses in a row"),
    k("timing.publish_margin_s", "s", "paced mode: wall-clock time the controller keeps back before each command's deadline (a solve must end by the deadline less this); below the deadline budget"),
    k("environment.interval_s", "s", "the slowly varying environment (density, Sun, shadow) is evaluated this often and interpolated (0: every plant step)"),
    k("report.settled_after_s", "s", "the summary's settled figures are taken from this simulated time on (a campaign trial: from the campaign's warmup_s, also with `--trial K`)"),
    k("report.settle_threshold_arcsec", "″", "settling time = first instant after which the LOS error stays below this"),
    opt("requirements.rms_los_max_arcsec", "″", "the run fails (exit 1) when its RMS LOS error over the measured window (a run: all of it; a campaign trial: after warmup_s) is above this", "0.5"),
    opt("requirements.settled_p99_max_arcsec", "″", "fails when the settled window's 99th-percentile LOS error is above this (or the window is empty)", "1.0"),
    opt("requirements.settling_time_max_s", "s", "fails when the settling time ([report] settle_threshold_arcsec) is later than this, or the run never settles", "60.0"),
    opt("requirements.max_deadline_misses", "ticks", "fails on more deadline misses than this (paced mode; a whole number)", "0"),
    opt("requirements.max_late_solves", "ticks", "fails on more late-solve LQR fallbacks than this (paced mode; a whole number)", "0"),
    opt("requirements.nees_max", "", "fails when the mean 15-state NEES is above this (a consistent filter averages 15)", "45.0"),
    opt("requirements.max_fallbacks", "ticks", "fails on more failed-QP LQR fallbacks than this (a whole number)", "0"),
];

/// Each scenario section and the Rust type whose doc comments document it
/// (the README's table is checked against this list).
pub const SECTIONS: &[(&str, &str)] = &[
    ("clock", "finepoint_runtime::scenario::ClockConfig"),
    ("orbit", "finepoint_runtime::scenario::OrbitConfig"),
    ("target", "finepoint_runtime::scenario::TargetConfig"),
    ("initial", "finepoint_runtime::scenario::InitialConfig"),
    ("spacecraft", "finepoint_plant::spacecraft::SpacecraftConfig"),
    ("true_spacecraft", "finepoint_runtime::scenario::TrueSpacecraftConfig"),
    ("actuator", "finepoint_runtime::scenario::ActuatorConfig"),
    ("gyro", "finepoint_sensors::gyro::GyroConfig"),
    ("star_tracker", "finepoint_sensors::star_tracker::StarTrackerConfig"),
    ("telescope", "finepoint_sensors::telescope::TelescopeConfig"),
    ("magnetometer", "finepoint_sensors::magnetometer::MagnetometerConfig"),
    ("tachometer", "finepoint_sensors::tachometer::TachometerConfig"),
    ("sensing_budget", "finepoint_sensors::budget::SensingBudget"),
    ("estimator", "finepoint_estimator::MekfConfig"),
    ("controller", "finepoint_controller::ControllerConfig"),
    ("flight_model", "finepoint_runtime::scenario::FlightModelConfig"),
    ("timing", "finepoint_runtime::scenario::TimingConfig"),
    ("environment", "finepoint_plant::environment::EnvironmentConfig"),
    ("report", "finepoint_runtime::scenario::ReportConfig"),
    ("requirements", "finepoint_runtime::scenario::RequirementsConfig"),
];
