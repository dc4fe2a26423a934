//! `finepoint disturbances`: the Monte Carlo disturbance-torque spectrum, a
//! shortcut for the spectrum campaign over the default scenario; and the
//! spectrum kind of `finepoint campaign`, which it runs through.

use super::CommandError;
use crate::campaign::Plan;
use crate::disturbance_campaign::{run_spectrum, run_spectrum_trial, CampaignOptions};
use crate::output::OutputDir;
use finepoint_plant::spacecraft::InertiaDispersion;
use finepoint_plant::validate::{in_range, non_negative, ConfigError};
use std::path::Path;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// The inertia and CG dispersion from the CLI's units: `--inertia-pct`
/// (1σ of each principal moment, percent, 0–50), `--inertia-deg` (1σ
/// principal-axis rotation per axis, degrees, 0–90) and `--cg-offset-m`;
/// a rejected value names its option.
pub fn inertia_from_cli(inertia_pct: f64, inertia_deg: f64, cg_offset_m: f64) -> Result<InertiaDispersion, ConfigError> {
    in_range("--inertia-pct", inertia_pct, 0.0, 50.0)?;
    in_range("--inertia-deg", inertia_deg, 0.0, 90.0)?;
    non_negative("--cg-offset-m", cg_offset_m)?;
    Ok(InertiaDispersion { moment_sigma: inertia_pct / 100.0, axis_sigma_deg: inertia_deg, cg_offset_m })
}

/// What `finepoint disturbances` was asked.
#[derive(Debug, Clone)]
pub struct DisturbancesRequest {
    /// Campaign options.
    pub options: CampaignOptions,
    /// Output directory.
    pub out: PathBuf,
    /// Print summary.json to stdout instead of text.
    pub json: bool,
    /// Set by SIGINT/SIGTERM: the trials that finished are written, then exit 130/143.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// Run the campaign, write its files, print its summary: the spectrum
/// campaign of these options over the default scenario, through the code
/// `finepoint campaign` runs a `kind = "spectrum"` file with; `Ok(false)`
/// when a trial failed (its line in trials.jsonl says why).
pub fn run(r: &DisturbancesRequest) -> Result<bool, CommandError> {
    r.options.validate()?;
    let plan = r.options.plan()?;
    let out = OutputDir::create(&r.out)?;
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let Some(run) = run_spectrum(&plan, &out, jobs, None, r.stop.as_deref())? else {
        eprintln!("disturbances stopped before any trial finished: nothing written");
        return Err(CommandError::Interrupted("no disturbance trial had finished; nothing written".into()));
    };
    let s = &run.summary;
    if r.json {
        println!("{}", serde_json::to_string_pretty(s).expect("summary serialises"));
    } else {
        print!("{}", s.text());
    }
    for p in &run.written {
        eprintln!("wrote {}", p.display());
    }
    if run.interrupted {
        eprintln!("disturbances interrupted: {} of {} trials finished; the files above combine just those", run.finished, run.of);
        return Err(CommandError::Interrupted(format!(
            "{} of {} disturbance trials finished and are written in {}",
            run.finished,
            run.of,
            r.out.display()
        )));
    }
    if s.failed > 0 {
        eprintln!("{} of {} disturbance trials failed (see trials.jsonl)", s.failed, s.trials);
    }
    Ok(s.failed == 0)
}

/// What `finepoint campaign` asked of a spectrum campaign.
#[derive(Debug, Clone)]
pub struct SpectrumAsk {
    /// Trials run at once.
    pub jobs: usize,
    /// Run only trials with index mod n = i.
    pub shard: Option<(u64, u64)>,
    /// Rerun only this trial.
    pub trial: Option<u64>,
    /// `--record` was given (a spectrum trial has no messages to record).
    pub record: bool,
    /// With `trial`: the output directory holds the campaign's own outputs,
    /// so the rerun's line goes into `trial-K/` and its trials.jsonl stays whole.
    pub in_campaign_outputs: bool,
}

/// `finepoint campaign` of a `kind = "spectrum"` file; `Ok(false)` when a trial failed.
pub fn run_spectrum_campaign(
    plan: &Plan,
    root: &Path,
    out: &OutputDir,
    ask: &SpectrumAsk,
    stop: Option<&AtomicBool>,
) -> Result<bool, CommandError> {
    if ask.record {
        return Err(CommandError::Usage(
            "`--record` records a closed-loop trial's messages: a kind = \"spectrum\" trial has none".into(),
        ));
    }
    let total = plan.trials();
    if let Some(k) = ask.trial {
        if ask.shard.is_some() {
            return Err(CommandError::Usage("`--trial` reruns one trial: it does not take `--shard`".into()));
        }
        if k >= total {
            return Err(CommandError::Usage(format!("`--trial {k}`: the campaign has trials 0..{}", total - 1)));
        }
        let started = Instant::now();
        let dir = OutputDir::create(root.join(format!("trial-{k}")))?;
        let Some((rec, samples, written)) = run_spectrum_trial(plan, k, &dir, stop)? else {
            return Err(CommandError::Interrupted(format!("trial {k} was stopped; nothing written")));
        };
        let line = serde_json::to_string(&rec).expect("trial records serialise");
        let line_out = if ask.in_campaign_outputs { &dir } else { out };
        line_out.write_bytes("trials.jsonl", format!("{line}\n").as_bytes())?;
        for p in &written {
            eprintln!("wrote {}", p.display());
        }
        let wall = started.elapsed().as_secs_f64();
        println!(
            "trial {k}: {} ({}), {samples} torque samples in {wall:.2} s",
            rec.status,
            rec.reason.as_deref().unwrap_or("ok")
        );
        println!("{line}");
        return Ok(!rec.failed());
    }
    let Some(run) = run_spectrum(plan, out, ask.jobs, ask.shard, stop)? else {
        eprintln!("campaign stopped before any trial finished: nothing written");
        return Err(CommandError::Interrupted("no trial had finished; nothing written".into()));
    };
    print!("{}", run.summary.text());
    let t = run.work.throughput();
    println!(
        "{} — {} trials, {} failed, {:.1} s: {:.2} trials/s, {:.0} torque samples/s over {} jobs",
        run.summary.campaign, run.summary.trials, run.summary.failed, run.work.wall_s, t.trials_per_s, t.ticks_per_s, t.jobs
    );
    eprintln!(
        "wrote {}/{{trials.jsonl,trials.csv,spectrum.csv,spectrum.svg,summary.json,envelope.bin,campaign.json}}",
        root.display()
    );
    if run.interrupted {
        eprintln!(
            "campaign interrupted: {} of {} trials finished and are in the outputs above (campaign.json says so; `campaign merge` refuses it)",
            run.finished, run.of
        );
        return Err(CommandError::Interrupted(format!(
            "{} of {} trials finished and are written in {}",
            run.finished,
            run.of,
            root.display()
        )));
    }
    Ok(run.summary.failed == 0)
}
