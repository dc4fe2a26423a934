//! Dispatch: each subcommand's arguments checked and turned into the
//! runtime's request, and the command run.

use crate::args::*;
use crate::bench_cli;
use crate::study_args::*;
use finepoint_plant::orbit::OrbitDispersion;
use finepoint_runtime::commands::{
    bench_ipc, bench_loop, bench_mpc, campaign, clean, disturbances, replay, run, scenario, sensing, CommandError, EXIT_SIGTERM,
};
use finepoint_runtime::disturbance_campaign::CampaignOptions;
use finepoint_runtime::nodes::NodeError;
use finepoint_runtime::process::{run_child, watch_signals, ChildError, ChildOptions, Role, StopSignals};
use finepoint_runtime::scenario::{parse_overrides, Override};
use finepoint_runtime::scheduler::{IpcOptions, Mode};
use finepoint_runtime::transport::ipc::WaitStrategy;
use std::process::ExitCode;
use std::sync::Arc;

/// The most `--spin-us` accepted: one second of polling per wait.
const MAX_SPIN_US: u64 = 1_000_000;

/// A usage error (exit 2).
pub(crate) fn usage(message: String) -> anyhow::Error {
    CommandError::Usage(message).into()
}

pub(crate) fn ipc_options(spin_us: u64, stop: &Signals, pin: Option<Vec<usize>>) -> anyhow::Result<IpcOptions> {
    if spin_us > MAX_SPIN_US {
        return Err(usage(format!("`--spin-us` = {spin_us} is not allowed: at most {MAX_SPIN_US} (1 s)")));
    }
    let wait = WaitStrategy::from_spin_us(spin_us);
    let pin = match pin {
        None => None,
        Some(v) if v.len() != 3 => {
            return Err(usage(format!("`--pin` takes three CPUs (scheduler,estimator,controller), got {}", v.len())))
        }
        Some(v) => {
            let ncpu = finepoint_runtime::process::online_cpus();
            if let Some(bad) = v.iter().find(|c| **c >= ncpu) {
                return Err(usage(format!("`--pin` names CPU {bad}, but this machine has CPUs 0..{}", ncpu - 1)));
            }
            Some([v[0], v[1], v[2]])
        }
    };
    let exe = std::env::current_exe()?;
    Ok(IpcOptions { exe, wait, stop: Some(Arc::clone(&stop.stop)), prefix: None, pin, external: Default::default() })
}

/// Parse `--set` arguments (a bad one is a usage error).
pub(crate) fn overrides(set: &[String]) -> anyhow::Result<Vec<Override>> {
    parse_overrides(set).map_err(usage)
}

/// What SIGINT and SIGTERM set (see `finepoint_runtime::process::watch_signals`).
pub(crate) type Signals = StopSignals;

pub(crate) fn dispatch(cli: Cli, signals: &mut Option<Signals>) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Replay(a) => {
            let sig = signals.insert(watch_signals()?);
            let transport = match a.transport {
                TransportArg::Inproc => run::Transport::Inproc,
                TransportArg::Ipc => run::Transport::Ipc(ipc_options(0, sig, None)?),
            };
            if !replay::run_replay(&a.log, &transport, a.full, Some(sig.stop.as_ref()), a.junit.as_deref())? {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Log(a) => replay::run_log(&a.log, a.csv.as_ref(), a.mcap.as_ref(), a.scenario)?,
        Command::Scenario(a) => scenario::run(a.resolve.as_deref(), &overrides(&a.set)?)?,
        Command::Bench { kind: bench_cli::BenchKind::Mpc(a) } => {
            let set = overrides(a.set())?;
            if a.realtime() {
                let got = finepoint_runtime::process::realtime::apply(true);
                eprintln!("realtime: {}", got.text());
            }
            bench_mpc::run(&a.request(set))?
        }
        Command::Bench { kind: bench_cli::BenchKind::Ipc(a) } => {
            let sig = signals.insert(watch_signals()?);
            bench_ipc::run(&a.request(std::env::current_exe()?, Arc::clone(&sig.stop)))?;
        }
        Command::Bench { kind: bench_cli::BenchKind::Loop(a) } => {
            let set = overrides(a.set())?;
            let sig = signals.insert(watch_signals()?);
            let ipc = ipc_options(0, sig, None)?;
            bench_loop::run(&a.request(set, ipc))?
        }
        Command::Run(a) => {
            let set = overrides(&a.set)?;
            let speedup = match (a.mode, a.speedup) {
                (ModeArg::Paced, s) => s.unwrap_or(1.0),
                (ModeArg::Lockstep, None) => 1.0,
                (ModeArg::Lockstep, Some(_)) => {
                    return Err(usage(
                        "`--speedup` only applies with `--mode paced` (lockstep runs as fast as the nodes allow)".into(),
                    ))
                }
            };
            if !(speedup.is_finite() && speedup > 0.0) {
                return Err(usage(format!("`--speedup` = {speedup} is not allowed: a finite number > 0")));
            }
            if matches!(a.transport, TransportArg::Inproc) {
                if a.spin_us != 0 {
                    return Err(usage(
                        "`--spin-us` only applies with `--transport ipc` (inproc threads block on channels)".into(),
                    ));
                }
                if a.pin.is_some() {
                    return Err(usage("`--pin` only applies with `--transport ipc` (it pins the three processes)".into()));
                }
            }
            let sig = signals.insert(watch_signals()?);
            let transport = match a.transport {
                TransportArg::Inproc if !a.external.external.is_empty() => {
                    return Err(usage("`--external` needs `--transport ipc` (an external node is another process)".into()))
                }
                TransportArg::Inproc => run::Transport::Inproc,
                TransportArg::Ipc => {
                    let mut o = ipc_options(a.spin_us, sig, a.pin)?;
                    o.external = a.external.options(&a.scenario).map_err(usage)?;
                    run::Transport::Ipc(o)
                }
            };
            let mode = match a.mode {
                ModeArg::Lockstep => Mode::Lockstep,
                ModeArg::Paced => Mode::Paced { speedup },
            };
            let ok = run::run(&run::RunRequest {
                scenario: a.scenario,
                transport,
                mode,
                out: a.out,
                json: a.json,
                record: a.record,
                mcap: a.mcap,
                stop: Some(Arc::clone(&sig.stop)),
                overrides: set,
                realtime: a.realtime,
                junit: a.junit,
            })?;
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Clean(a) => {
            clean::run(a.dry_run);
        }
        Command::Campaign(a) => {
            let ok = match (a.merge, a.campaign) {
                (Some(CampaignCommand::Merge { dirs, out }), _) => campaign::run_merge(&dirs, &out)?,
                (None, Some(file)) => {
                    let sig = signals.insert(watch_signals()?);
                    let transport = match a.transport {
                        CampaignTransportArg::Direct => campaign::TrialTransport::Direct,
                        CampaignTransportArg::Inproc => campaign::TrialTransport::Nodes(run::Transport::Inproc),
                        CampaignTransportArg::Ipc => {
                            campaign::TrialTransport::Nodes(run::Transport::Ipc(ipc_options(0, sig, None)?))
                        }
                    };
                    campaign::run(&campaign::CampaignRequest {
                        file,
                        trials: a.trials,
                        jobs: a.jobs,
                        shard: a.shard,
                        trial: a.trial,
                        transport,
                        out: a.out,
                        record: a.record,
                        stop: Some(Arc::clone(&sig.stop)),
                        overrides: overrides(&a.set)?,
                        junit: a.junit,
                        require_pass_rate: a.require_pass_rate,
                    })?
                }
                (None, None) => {
                    return Err(usage("`campaign` needs a campaign file (or `campaign merge DIR… --out DIR`)".into()))
                }
            };
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
        Command::Node(a) => {
            let role = match a.role {
                RoleArg::Estimator => Role::Estimator,
                RoleArg::Controller => Role::Controller,
                RoleArg::BenchPong => {
                    bench_ipc::serve_pong(&a.prefix, a.cpu, a.parent_pid)?;
                    return Ok(ExitCode::SUCCESS);
                }
            };
            let wait = WaitStrategy::from_spin_us(a.spin_us.min(MAX_SPIN_US));
            let opts = ChildOptions {
                wait,
                cpu: a.cpu,
                parent_pid: a.parent_pid,
                external: a.external,
                realtime: a.realtime,
                paced_speedup: a.paced_speedup,
            };
            match run_child(role, &a.prefix, &opts) {
                Ok(_) => {}
                // Told to stop by the scheduler: nothing to report.
                Err(ChildError::Node(NodeError::Stopped { reason: "SIGINT or SIGTERM", .. })) => {
                    return Ok(ExitCode::from(EXIT_SIGTERM))
                }
                Err(e) => return Err(e.into()),
            }
        }
        Command::Sensing(a) => sensing::run(&sensing::SensingRequest {
            aperture_mm: a.aperture_mm,
            mag: a.mag,
            rate_hz: a.rate_hz,
            json: a.json,
            rate_sweep: a.rate_sweep,
            grasp_sweep: a.grasp_sweep,
            fov_deg: a.fov_deg,
            limit_mag: a.limit_mag,
            out: a.out,
        })?,
        Command::Disturbances(a) => {
            let ok = disturbances::run(&disturbances::DisturbancesRequest {
                stop: Some(Arc::clone(&signals.insert(watch_signals()?).stop)),
                options: CampaignOptions {
                    trials: a.trials,
                    seed: a.seed,
                    periods: a.periods,
                    sample_rate_hz: a.sample_rate_hz,
                    orbit: OrbitDispersion {
                        altitude_min_km: a.alt_min_km,
                        altitude_max_km: a.alt_max_km,
                        eccentricity_max: a.ecc_max,
                        ..Default::default()
                    },
                    inertia: disturbances::inertia_from_cli(a.inertia_pct, a.inertia_deg, a.cg_offset_m)
                        .map_err(CommandError::from)?,
                },
                out: a.out,
                json: a.json,
            })?;
            if !ok {
                return Ok(ExitCode::FAILURE);
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
