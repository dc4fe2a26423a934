//! What an external node is told at start-up, from the scenario's *flight
//! model* (never the simulated truth): the environment the scheduler prints
//! (and writes with `--external-env FILE`, as JSON and as a shell file) and
//! the start-up data of the accepted [`HelloReply`]. Both come from one
//! [`StartupData`], so they cannot disagree.

use crate::run_error::RunError;
use crate::scenario::Scenario;
use finepoint_msgs::{actuator, command_mode, role, HelloReply, MAX_WHEELS, REPLY_MAGIC};
use finepoint_plant::wheels::RPM_TO_RAD_S;
use std::path::{Path, PathBuf};

/// The environment variable that carries the run's iceoryx2 prefix.
pub const ENV_PREFIX: &str = "FINEPOINT_PREFIX";

/// The flight model's values an outside law needs, as a [`HelloReply`]
/// carries them (an accepted reply with `pid` and `role` still 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartupData(pub HelloReply);

impl StartupData {
    /// From `scn`'s flight model; `command` is the run's `--external-command`
    /// ([`command_mode`]) for an external controller.
    pub fn new(scn: &Scenario, command: u32) -> Result<Self, RunError> {
        let flight = scn.flight_model().map_err(|e| RunError::Build(e.to_string()))?;
        let q = scn.target.attitude();
        let j = flight.inertia_b_kg_m2;
        let mut r = HelloReply {
            magic: REPLY_MAGIC,
            contract_version: finepoint_msgs::CONTRACT_VERSION,
            accepted: 1,
            command_mode: command,
            period_s: scn.clock.period_s,
            target_q_rn: [q.w, q.i, q.j, q.k],
            torque_limit_nm: flight.torque_limit_nm,
            ..Default::default()
        };
        for (row, out) in r.inertia_b_kg_m2.chunks_exact_mut(3).enumerate() {
            out.copy_from_slice(&[j[(row, 0)], j[(row, 1)], j[(row, 2)]]);
        }
        if let Some(set) = &flight.wheels {
            r.actuator = actuator::REACTION_WHEELS;
            let axes = set.spin_axes_b();
            r.wheel_count = axes.len().min(MAX_WHEELS) as u32;
            for (a, out) in axes.iter().zip(r.wheel_axes_b.chunks_exact_mut(3)) {
                out.copy_from_slice(a.as_slice());
            }
            r.wheel_inertia_kg_m2 = set.inertia_kg_m2;
            r.wheel_torque_limit_nm = set.torque_limit_nm;
            r.wheel_speed_limit_rad_s = set.speed_limit_rpm * RPM_TO_RAD_S;
            r.wheel_torque_lsb_nm = set.torque_lsb_nm;
            r.wheel_viscous_nm_s_rad = set.viscous_nm_s_rad;
            r.wheel_coulomb_nm = set.coulomb_nm;
            r.wheel_coulomb_smoothing_rad_s = set.coulomb_smoothing_rad_s;
        }
        if let Some(m) = &flight.magnetorquer {
            r.magnetorquer = 1;
            r.dipole_limit_am2 = m.dipole_limit_am2;
        }
        Ok(Self(r))
    }

    /// The accepted reply to the Hello of `pid` in role `role_code`.
    pub fn accepted(&self, pid: u32, role_code: u32) -> HelloReply {
        let mut r = self.0;
        r.pid = pid;
        r.role = role_code;
        if role_code != role::CONTROLLER {
            r.command_mode = command_mode::NONE;
        }
        r
    }

    /// The environment of an external `role` under `prefix`, `NAME=value`
    /// in print order (docs/wire-contract.md lists every variable).
    pub fn environment(&self, prefix: &str, role: &str) -> Vec<(String, String)> {
        let r = &self.0;
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",");
        let mode = if role == "controller" { r.command_mode } else { command_mode::NONE };
        let mut env: Vec<(&str, String)> = vec![
            (ENV_PREFIX, prefix.into()),
            ("FINEPOINT_ROLE", role.into()),
            ("FINEPOINT_SCHEDULER_PID", std::process::id().to_string()),
            ("FINEPOINT_CONTRACT_VERSION", r.contract_version.to_string()),
            ("FINEPOINT_EXTERNAL_COMMAND", command_mode::name(mode).unwrap_or("none").into()),
            ("FINEPOINT_PERIOD_S", format!("{:e}", r.period_s)),
            ("FINEPOINT_TARGET_Q_RN", list(&r.target_q_rn)),
            ("FINEPOINT_INERTIA_B_KG_M2", list(&r.inertia_b_kg_m2)),
            ("FINEPOINT_TORQUE_LIMIT_NM", format!("{:e}", r.torque_limit_nm)),
            ("FINEPOINT_ACTUATOR", if r.actuator == actuator::REACTION_WHEELS { "reaction_wheels" } else { "ideal" }.into()),
            ("FINEPOINT_WHEEL_COUNT", r.wheel_count.to_string()),
        ];
        if r.wheel_count > 0 {
            let n = r.wheel_count as usize;
            env.extend([
                ("FINEPOINT_WHEEL_AXES_B", list(&r.wheel_axes_b[..3 * n])),
                ("FINEPOINT_WHEEL_INERTIA_KG_M2", format!("{:e}", r.wheel_inertia_kg_m2)),
                ("FINEPOINT_WHEEL_TORQUE_LIMIT_NM", format!("{:e}", r.wheel_torque_limit_nm)),
                ("FINEPOINT_WHEEL_SPEED_LIMIT_RAD_S", format!("{:e}", r.wheel_speed_limit_rad_s)),
                ("FINEPOINT_WHEEL_TORQUE_LSB_NM", format!("{:e}", r.wheel_torque_lsb_nm)),
                (
                    "FINEPOINT_WHEEL_FRICTION",
                    list(&[r.wheel_viscous_nm_s_rad, r.wheel_coulomb_nm, r.wheel_coulomb_smoothing_rad_s]),
                ),
                ("FINEPOINT_DIPOLE_LIMIT_AM2", list(&r.dipole_limit_am2)),
            ]);
        }
        env.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
    }
}

/// Where `--external-env FILE` writes: FILE itself (JSON) and FILE with
/// the extension `sh` (a POSIX shell file of `export NAME='value'` lines).
pub fn env_file_paths(file: &Path) -> (PathBuf, PathBuf) {
    (file.to_path_buf(), file.with_extension("sh"))
}

/// Write the environment of every external role: JSON (one object per
/// role, `{"controller": {"FINEPOINT_PREFIX": "…", …}}`) and the shell
/// file (the variables every role shares, plus `FINEPOINT_ROLE` when one
/// role is external). Each file is written whole under a temporary name
/// and renamed, so a script that waits for it never reads half a file.
pub fn write_env_files(file: &Path, envs: &[(&str, Vec<(String, String)>)]) -> std::io::Result<()> {
    let (json_path, sh_path) = env_file_paths(file);
    let mut json = serde_json::Map::new();
    for (role, env) in envs {
        let vars = env.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect();
        json.insert(role.to_string(), serde_json::Value::Object(vars));
    }
    let mut sh = String::from("# finepoint run --external: the environment of its external node(s)\n");
    if let Some((_, first)) = envs.first() {
        for (k, v) in first {
            // With both roles external, what differs by role is left to each node.
            if envs.len() > 1 && (k == "FINEPOINT_ROLE" || k == "FINEPOINT_EXTERNAL_COMMAND") {
                continue;
            }
            sh.push_str(&format!("export {k}='{v}'\n"));
        }
    }
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(json)).map_err(std::io::Error::other)? + "\n";
    write_whole(&sh_path, &sh)?;
    write_whole(&json_path, &text)
}

/// Write `text` to `path` through a temporary file in the same directory.
fn write_whole(path: &Path, text: &str) -> std::io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".partial");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}
