//! `finepoint run`'s external-node options (`--external`,
//! `--external-timeout-s`, `--external-command`, `--external-env`): parsing
//! and the checks that need no scenario; the work is in
//! `finepoint_runtime::process::external`.

use clap::Args;
use finepoint_msgs::command_mode;
use finepoint_runtime::process::ExternalOptions;
use std::path::{Path, PathBuf};

/// A role another process serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExternalRole {
    /// The estimator (reads `sensors`, writes `estimate`)
    Estimator,
    /// The controller (reads `estimate`, writes `command`)
    Controller,
}

/// What an external controller commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExternalCommand {
    /// A body torque (`torque_b_nm`); with reaction wheels finepoint allocates it to the flight model's wheel set
    BodyTorque,
    /// Wheel motor torques and a magnetorquer dipole (`wheel_torque_nm`, `dipole_b_am2`), applied as given
    Wheels,
}

/// The external-node options of `run` (docs/wire-contract.md).
#[derive(Debug, Args)]
pub struct ExternalArgs {
    /// iceoryx2: do not start this node; wait for an external process to take its place (docs/wire-contract.md)
    #[arg(long, value_enum, value_delimiter = ',')]
    pub external: Vec<ExternalRole>,
    /// How long to wait for the external nodes to connect [s]
    #[arg(long, default_value_t = 30.0)]
    pub external_timeout_s: f64,
    /// What the external controller commands (its Hello must say the same) [default: body-torque]
    #[arg(long, value_enum)]
    pub external_command: Option<ExternalCommand>,
    /// Also write the external nodes' environment to FILE (JSON) and beside it as FILE with the extension .sh (a shell file to source)
    #[arg(long, value_name = "FILE")]
    pub external_env: Option<PathBuf>,
}

impl ExternalArgs {
    /// The options, or a usage message (exit 2).
    pub fn options(&self, scenario: &Path) -> Result<ExternalOptions, String> {
        let t = self.external_timeout_s;
        if !(t.is_finite() && (0.1..=86_400.0).contains(&t)) {
            return Err(format!("`--external-timeout-s` = {t} is not allowed: 0.1 to 86400 s"));
        }
        let mut roles: Vec<&'static str> = Vec::new();
        for r in &self.external {
            let name = match r {
                ExternalRole::Estimator => "estimator",
                ExternalRole::Controller => "controller",
            };
            if !roles.contains(&name) {
                roles.push(name);
            }
        }
        if self.external_command.is_some() && !roles.contains(&"controller") {
            return Err("`--external-command` applies to an external controller: add `--external controller`".into());
        }
        if let Some(file) = &self.external_env {
            if roles.is_empty() {
                return Err("`--external-env` needs `--external estimator|controller`".into());
            }
            if file.extension().is_some_and(|e| e == "sh") {
                return Err(format!(
                    "`--external-env` {}: name the JSON file (e.g. env.json); the shell file is written beside it with the extension .sh",
                    file.display()
                ));
            }
        }
        Ok(ExternalOptions {
            roles,
            timeout: std::time::Duration::from_secs_f64(t),
            scenario: Some(scenario.to_path_buf()),
            command: match self.external_command {
                Some(ExternalCommand::Wheels) => command_mode::WHEELS,
                _ => command_mode::BODY_TORQUE,
            },
            env_file: self.external_env.clone(),
        })
    }
}
