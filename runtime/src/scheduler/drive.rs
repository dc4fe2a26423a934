//! The scheduler loop, generic over the transport's scheduler-side ports.

use super::allocate::BodyTorqueAllocation;
use super::misses::Misses;
use super::numeric::FiniteCheck;
use super::pending::{arrival_ns, stamp_late_command, Pending};
use super::receive::{receive_for, Watch};
use super::{sleep_until_mono_ns, RunError};
use crate::nodes::Ticked;
use crate::pace::Pace;
use crate::plant_sim::{ActuatorCommand, Interval, PlantSim, Truth};
use crate::scenario::{ApplyCommand, Scenario};
use crate::transport::{monotonic_ns, Publisher, Subscriber};
use finepoint_msgs::{status, Command, Estimate, SensorSample};
use nalgebra::Vector3;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Lockstep or paced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Wait for every command (deterministic).
    Lockstep,
    /// Release ticks at wall-clock instants, `speedup`× faster than real time.
    Paced {
        /// Simulated seconds per wall-clock second.
        speedup: f64,
    },
}

impl Mode {
    /// The wall-clock schedule (None in lockstep).
    pub fn pace(&self, scn: &Scenario) -> Option<Pace> {
        match *self {
            Mode::Lockstep => None,
            Mode::Paced { speedup } => Some(Pace::new(scn, speedup)),
        }
    }

    /// Wall-clock length of a tick, ns (0 in lockstep: no pace).
    pub fn wall_period_ns(&self, scn: &Scenario) -> u64 {
        self.pace(scn).map_or(0, |p| p.period_ns)
    }

    /// The command's deadline after its tick's scheduled release, ns (0 in
    /// lockstep): `[timing] deadline_fraction` of the wall-clock period.
    pub fn deadline_budget_ns(&self, scn: &Scenario) -> u64 {
        self.pace(scn).map_or(0, |p| p.deadline_ns)
    }
}

/// Wall-clock facts of one tick (never part of a digest).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TickTiming {
    /// When the tick was released (sensors published), CLOCK_MONOTONIC ns.
    pub release_mono_ns: u64,
    /// Release lateness versus its scheduled instant (paced), ns.
    pub release_jitter_ns: u64,
    /// The command's deadline: the scheduled release plus the deadline
    /// budget, CLOCK_MONOTONIC ns (0 in lockstep).
    pub deadline_mono_ns: u64,
    /// When the scheduler received the command (0 if it missed), ns.
    pub command_received_mono_ns: u64,
    /// When a command that missed its deadline arrived after all: its
    /// publish stamp (0 if it never did, or did not miss), ns.
    pub late_command_received_mono_ns: u64,
    /// When the controller received the estimate of that late command
    /// (its `received_mono_ns`; 0 if none arrived), ns.
    pub late_command_input_mono_ns: u64,
    /// Whether the command missed its deadline (the last one was held):
    /// none was published by the deadline.
    pub missed: bool,
    /// Whether no estimate arrived while the scheduler waited for it.
    pub estimate_missing: bool,
    /// Whether that missing estimate arrived later: the record's estimate is
    /// then the estimator's own for this tick (else a stand-in with valid = 0).
    pub estimate_late: bool,
}

/// Everything that happened in one tick.
#[derive(Debug, Clone, Copy)]
pub struct TickRecord {
    /// The true state at t_k.
    pub truth: Truth,
    /// What the sensors published.
    pub sample: SensorSample,
    /// What the estimator published for this tick (also when it arrived
    /// late: see `timing.estimate_late`); a stand-in with valid = 0 when it
    /// never arrived.
    pub estimate: Estimate,
    /// The command used: the controller's, or a HELD stand-in after a miss.
    pub command: Command,
    /// The torque the actuator produced from the switch on (after
    /// `interval.switch_steps` plant steps) until t_k+1.
    pub applied_b_nm: Vector3<f64>,
    /// What happened inside [t_k, t_k+1): when the command took effect, and
    /// the line-of-sight error over the internal steps.
    pub interval: Interval,
    /// Wall-clock timing.
    pub timing: TickTiming,
}

/// The scheduler's side of a run, whatever the transport.
pub struct Ports<'a> {
    /// Publishes sensor samples.
    pub sensors: &'a mut dyn Publisher<SensorSample>,
    /// Observes the estimator's output.
    pub estimates: &'a mut dyn Subscriber<Estimate>,
    /// Receives the controller's output.
    pub commands: &'a mut dyn Subscriber<Command>,
    /// Called while waiting; returns an error when a peer is known dead.
    pub liveness: &'a mut dyn FnMut() -> Result<(), RunError>,
    /// Set by a signal handler to stop the run.
    pub stop: Option<&'a AtomicBool>,
    /// How long a peer may stay silent before the run fails (`[timing] peer_timeout_s`).
    pub peer_timeout: Duration,
    /// An external controller's body torque to allocate to the wheels
    /// (`--external-command body_torque` with reaction wheels), else None.
    pub allocation: Option<&'a BodyTorqueAllocation>,
}

impl<'a> Ports<'a> {
    /// The publishers and subscribers, and what to watch while waiting.
    #[allow(clippy::type_complexity)]
    pub fn split(
        self,
    ) -> (&'a mut dyn Publisher<SensorSample>, &'a mut dyn Subscriber<Estimate>, &'a mut dyn Subscriber<Command>, Watch<'a>) {
        let watch = Watch { liveness: self.liveness, stop: self.stop, peer_timeout: self.peer_timeout };
        (self.sensors, self.estimates, self.commands, watch)
    }
}

/// What a drive produced: how many ticks finished (each went to
/// `on_tick`, none is kept), and why it ended early, if it did.
pub struct DriveOutcome {
    /// Ticks finished and handed to `on_tick` (all, or those before the failure).
    pub ticks: u64,
    /// Why the run stopped before its last tick (None: it completed).
    pub failure: Option<RunError>,
}

/// Options of a drive.
pub struct DriveOptions<'a> {
    /// Lockstep or paced.
    pub mode: Mode,
    /// Called with every finished tick, in tick order, once it is final
    /// (the recorder, the trajectory writer and the running statistics);
    /// the drive keeps no record of it.
    pub on_tick: &'a mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
}

/// Drive the plant over any transport's scheduler-side ports. Each finished
/// tick goes to `opts.on_tick` and is dropped. A failure or a stop ends the
/// drive with the ticks finished so far handed on; the nodes are sent the
/// stop message either way.
pub fn drive(scn: &Scenario, opts: DriveOptions<'_>, ports: Ports<'_>) -> DriveOutcome {
    let allocation = ports.allocation;
    let (sensors, estimates, commands, mut watch) = ports.split();
    let mut pending = Pending::new(opts.on_tick);
    let io = Io { sensors, estimates, commands, allocation };
    let result = drive_ticks(scn, opts.mode, io, &mut watch, &mut pending);
    let flushed = pending.flush();
    let stopped = sensors.publish(&SensorSample::stop());
    let failure = match (result, flushed, stopped) {
        (Err(e), _, _) | (Ok(()), Err(e), _) => Some(e),
        (Ok(()), Ok(()), Err(e)) => Some(e.into()),
        (Ok(()), Ok(()), Ok(())) => None,
    };
    DriveOutcome { ticks: pending.emitted, failure }
}

/// In lockstep the controller waits on the estimator: when no command came,
/// name the estimator if its estimate for `tick` never arrived either.
fn blame_silent<S: Subscriber<Estimate> + ?Sized>(e: RunError, estimates: &mut S, tick: u64) -> RunError {
    let RunError::Silent { seconds, .. } = e else { return e };
    let mut seen = false;
    while let Ok(Some(m)) = estimates.receive(Duration::ZERO) {
        seen |= m.tick() == tick;
    }
    RunError::Silent { peer: if seen { "controller" } else { "estimator" }, seconds, tick }
}

/// The drive's channels, and the allocation of an external body torque.
struct Io<'a, 'b> {
    sensors: &'b mut dyn Publisher<SensorSample>,
    estimates: &'b mut dyn Subscriber<Estimate>,
    commands: &'b mut dyn Subscriber<Command>,
    allocation: Option<&'a BodyTorqueAllocation>,
}

fn drive_ticks(
    scn: &Scenario,
    mode: Mode,
    io: Io<'_, '_>,
    watch: &mut Watch<'_>,
    pending: &mut Pending<'_>,
) -> Result<(), RunError> {
    let Io { sensors, estimates, commands, allocation } = io;
    let mut plant = PlantSim::new(scn).map_err(|e| RunError::Build(e.to_string()))?;
    let (period_wall_ns, budget_ns) = (mode.wall_period_ns(scn), mode.deadline_budget_ns(scn));
    let t0 = monotonic_ns().saturating_add(period_wall_ns.saturating_mul(2));
    let delay_steps = scn.timing.delay_steps(&scn.clock);
    let mut held = ActuatorCommand::default();
    let mut misses = Misses::default();
    let (mut late_commands, mut late_estimates) = (Vec::new(), Vec::new());
    let mut finite = FiniteCheck::default();
    for k in 0..scn.ticks() {
        watch.check(k)?;
        let mut timing = TickTiming::default();
        // The sample is made before the wait, so that nothing but the
        // publish lies between the wake-up and the release.
        let (sample, truth) = plant.sample();
        finite.check(&sample, "sensors", k)?;
        let deadline = if period_wall_ns > 0 {
            let scheduled = t0.saturating_add(k.saturating_mul(period_wall_ns));
            if !sleep_until_mono_ns(scheduled, watch.stop) {
                return Err(RunError::Interrupted { tick: k });
            }
            timing.release_mono_ns = monotonic_ns();
            timing.release_jitter_ns = timing.release_mono_ns.saturating_sub(scheduled);
            timing.deadline_mono_ns = scheduled.saturating_add(budget_ns);
            Some(timing.deadline_mono_ns)
        } else {
            timing.release_mono_ns = monotonic_ns();
            None
        };
        sensors.publish(&sample)?;
        let received = receive_for(commands, "controller", k, deadline, watch, Some(&mut late_commands));
        pending.stamp_late_commands(&mut late_commands);
        // On time: published by the deadline (a command already waiting when
        // the scheduler looks after it is judged by its own stamp).
        let received = received.map_err(|e| blame_silent(e, estimates, k))?;
        let (on_time, late) = match received {
            Some(c) if deadline.is_none_or(|d| arrival_ns(&c) <= d) => (Some(c), None),
            other => (None, other),
        };
        if let Some(c) = late {
            stamp_late_command(&mut timing, &c);
        }
        let command = match on_time {
            Some(c) => {
                finite.check(&c, "command", k)?;
                timing.command_received_mono_ns = monotonic_ns();
                held = ActuatorCommand::from_command(&c);
                c
            }
            None => {
                timing.missed = true;
                let mut c = Command { tick: k, t_ns: sample.t_ns, status: status::HELD, ..Default::default() };
                held.fill(&mut c);
                c
            }
        };
        // The estimate for k was published before the controller could answer.
        // It is waited for until halfway from the command's deadline to the
        // next release, not up to that release: the plant's step and the
        // next sample must be done before it, or a missing estimate would
        // delay the next release by their cost.
        let est_deadline = deadline.map(|d| d + (period_wall_ns - budget_ns) / 2);
        let estimate = receive_for(estimates, "estimator", k, est_deadline, watch, Some(&mut late_estimates))?;
        for e in &late_estimates {
            finite.check(e, "estimate", e.tick)?;
        }
        pending.take_late_estimates(&mut late_estimates);
        timing.estimate_missing = estimate.is_none();
        let estimate = estimate.unwrap_or(Estimate { tick: k, t_ns: sample.t_ns, ..Default::default() });
        finite.check(&estimate, "estimate", k)?;
        let mut command = command;
        if let Some(a) = allocation.filter(|_| !timing.missed) {
            a.apply(&sample, &estimate, &mut command);
            held = ActuatorCommand::from_command(&command);
        }
        let switch_steps = match (scn.timing.apply_command, mode) {
            (ApplyCommand::AtArrival, Mode::Paced { speedup }) if !timing.missed => {
                let late_s = (timing.command_received_mono_ns - timing.release_mono_ns) as f64 * 1e-9 * speedup;
                (late_s / scn.clock.plant_step_s).round() as usize
            }
            (ApplyCommand::AtArrival, _) => 0,
            (ApplyCommand::AfterDelay, _) => delay_steps,
        };
        let (applied_b_nm, interval) = plant.advance(&held, switch_steps);
        let mut sample = sample;
        sample.publish_mono_ns = timing.release_mono_ns;
        let record = TickRecord { truth, sample, estimate, command, applied_b_nm, interval, timing };
        pending.push(record)?;
        if period_wall_ns > 0 {
            misses.count(k, &timing, budget_ns, scn.timing.max_consecutive_misses, watch)?;
        }
    }
    Ok(())
}
