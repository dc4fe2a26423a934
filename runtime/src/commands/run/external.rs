//! A run's external nodes as `run` reports them: their roles in the
//! summary, the checks of `--external…` that need the scenario, and the
//! outcome of a run that failed before its first tick.

use super::{new_stats, summarise_run, RunOutcome, Transport};
use crate::commands::CommandError;
use crate::run_report::{Processes, RunSummary};
use crate::scenario::Scenario;
use crate::scheduler::{Mode, RunError};

/// Say in the summary which nodes were the user's own processes.
pub(super) fn name_external(summary: &mut RunSummary, transport: &Transport) {
    if let Transport::Ipc(opts) = transport {
        summary.external = opts.external.roles.iter().map(|r| r.to_string()).collect();
        if opts.external.has("controller") {
            summary.controller_law = "external controller (the user's process)".into();
        }
    }
}

/// The outcome of a run that failed before its first tick (a node that
/// could not start, an external node refused or silent): no tick, status
/// "failed" and the reason, so that summary.json says what happened.
pub(super) fn failed_at_start(
    scn: &Scenario,
    transport: &Transport,
    mode: Mode,
    e: &RunError,
) -> Result<RunOutcome, CommandError> {
    let processes = Processes { scheduler: std::process::id(), estimator: 0, controller: 0 };
    let mut o = summarise_run(scn, transport.name(), transport.placement(), mode, new_stats(scn, mode, 0.0), processes, Some(e))?;
    name_external(&mut o.summary, transport);
    Ok(o)
}

/// The checks of `--external…` that need the scenario (exit 2), and the
/// removal of a previous run's `--external-env` files, so that a script
/// waiting for them never reads a stale prefix.
pub(super) fn prepare_external(scn: &Scenario, transport: &Transport) -> Result<(), CommandError> {
    let Transport::Ipc(opts) = transport else { return Ok(()) };
    let ext = &opts.external;
    if ext.has("controller") && ext.command == finepoint_msgs::command_mode::WHEELS {
        let wheels = scn.flight_model()?.wheels.is_some();
        if !wheels {
            return Err(CommandError::Usage(format!(
                "`--external-command wheels` needs reaction wheels: scenario {:?} has `[actuator] kind = \"ideal\"`; use body-torque (the default)",
                scn.name
            )));
        }
    }
    if let Some(file) = &ext.env_file {
        let (json, sh) = crate::process::env_file_paths(file);
        for p in [&json, &sh] {
            match std::fs::remove_file(p) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(CommandError::Usage(format!("`--external-env` {}: cannot replace it: {e}", p.display()))),
            }
        }
        let dir = json.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        if !dir.is_dir() {
            return Err(CommandError::Usage(format!(
                "`--external-env` {}: its directory {} does not exist",
                json.display(),
                dir.display()
            )));
        }
    }
    Ok(())
}
