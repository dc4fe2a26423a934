//! The finepoint command line: argument parsing and dispatch, nothing else.

mod args;
mod bench_cli;
mod dispatch;
mod external_cli;
mod study_args;

use args::Cli;
use dispatch::{dispatch, Signals};
use finepoint_runtime::commands::{CommandError, EXIT_SIGINT, EXIT_SIGTERM};
use std::io::Write as _;
use std::process::ExitCode;
use std::sync::atomic::Ordering;

/// The error and its causes, each cause printed once: a cause whose text
/// its parent's message already contains (thiserror's `{source}`) is skipped.
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !text.contains(&c) {
            text = format!("{text}: {c}");
        }
    }
    text
}

/// The exit code of an error (see `EXIT_CODES`).
fn exit_code(e: &anyhow::Error, signals: Option<&Signals>) -> u8 {
    let code = match e.downcast_ref::<CommandError>() {
        Some(c) => c.exit_code(),
        None => finepoint_runtime::commands::EXIT_FAILURE,
    };
    match signals {
        Some(s) if code == EXIT_SIGINT && s.term.load(Ordering::SeqCst) => EXIT_SIGTERM,
        _ => code,
    }
}

/// `-1` for a numeric option is its value (then refused by the option's
/// own check, naming it), not an unknown `-1` flag: in every subcommand.
fn negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.allow_negative_numbers(true).mut_subcommands(negative_numbers)
}

fn main() -> ExitCode {
    let mut signals = None;
    let matches = negative_numbers(<Cli as clap::CommandFactory>::command()).get_matches();
    let cli = match <Cli as clap::FromArgMatches>::from_arg_matches(&matches) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    match dispatch(cli, &mut signals) {
        Ok(code) => code,
        Err(e) => {
            // Not eprintln!, which panics when stderr is gone (a node whose
            // scheduler, the reader of its stderr, was killed).
            let _ = writeln!(std::io::stderr(), "error: {}", error_text(&e));
            ExitCode::from(exit_code(&e, signals.as_ref()))
        }
    }
}
