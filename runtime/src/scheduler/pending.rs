//! Finished ticks not yet handed on (paced mode). A tick whose command
//! missed its deadline, or whose estimate missed the scheduler's wait,
//! waits here with every tick behind it until what it missed arrives late
//! — the late command's stamps and the late estimate itself are then put
//! on it — or a later tick's command arrives on time: messages come in tick
//! order, so that settles every earlier tick. In lockstep nothing ever
//! waits. At most [`MAX_PENDING_TICKS`] are held (the run fails after
//! `[timing] max_consecutive_misses` misses in a row long before): memory
//! is bounded by the window, not by the run's length.

use super::{RunError, TickRecord};
use crate::transport::{monotonic_ns, Stamped};
use finepoint_msgs::{Command, Estimate};
use std::collections::VecDeque;

/// The most ticks held back waiting for a late message; the run fails
/// after `[timing] max_consecutive_misses` misses in a row anyway.
pub const MAX_PENDING_TICKS: usize = 4096;

/// When a message reached the scheduler's side: its publish stamp (it was
/// then in shared memory or the channel), or now when it carries none.
pub fn arrival_ns<T: Stamped>(m: &T) -> u64 {
    match m.stamped_ns() {
        0 => monotonic_ns(),
        stamp => stamp,
    }
}

/// Put a late command's stamps on its tick's timing.
pub fn stamp_late_command(t: &mut super::TickTiming, c: &Command) {
    t.late_command_received_mono_ns = arrival_ns(c);
    t.late_command_input_mono_ns = c.received_mono_ns;
}

/// Whether nothing more can come for this tick.
fn settled(r: &TickRecord) -> bool {
    let t = &r.timing;
    (!t.missed || t.late_command_received_mono_ns > 0) && (!t.estimate_missing || t.estimate_late)
}

/// The held ticks and where they go.
pub struct Pending<'a> {
    ticks: VecDeque<TickRecord>,
    /// Ticks handed on so far.
    pub emitted: u64,
    on_tick: &'a mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
}

impl<'a> Pending<'a> {
    /// Nothing held; finished ticks go to `on_tick`.
    pub fn new(on_tick: &'a mut dyn FnMut(&TickRecord) -> Result<(), RunError>) -> Self {
        Self { ticks: VecDeque::new(), emitted: 0, on_tick }
    }

    /// Put the commands that arrived late (drained) on their ticks.
    pub fn stamp_late_commands(&mut self, late: &mut Vec<Command>) {
        for c in late.drain(..) {
            if let Some(r) = self.ticks.iter_mut().find(|r| r.sample.tick == c.tick && r.timing.missed) {
                stamp_late_command(&mut r.timing, &c);
            }
        }
    }

    /// Put the estimates that arrived late (drained) in their ticks' records
    /// in place of the stand-ins.
    pub fn take_late_estimates(&mut self, late: &mut Vec<Estimate>) {
        for e in late.drain(..) {
            let waiting = |r: &&mut TickRecord| r.sample.tick == e.tick && r.timing.estimate_missing && !r.timing.estimate_late;
            if let Some(r) = self.ticks.iter_mut().find(waiting) {
                r.estimate = e;
                r.timing.estimate_late = true;
            }
        }
    }

    /// Add a finished tick; hand on every tick that is now final.
    pub fn push(&mut self, record: TickRecord) -> Result<(), RunError> {
        let answered = !record.timing.missed;
        self.ticks.push_back(record);
        if answered {
            return self.flush();
        }
        while self.ticks.len() > MAX_PENDING_TICKS || self.ticks.front().is_some_and(settled) {
            self.emit_front()?;
        }
        Ok(())
    }

    fn emit_front(&mut self) -> Result<(), RunError> {
        if let Some(r) = self.ticks.pop_front() {
            (self.on_tick)(&r)?;
            self.emitted += 1;
        }
        Ok(())
    }

    /// Hand on everything held.
    pub fn flush(&mut self) -> Result<(), RunError> {
        while !self.ticks.is_empty() {
            self.emit_front()?;
        }
        Ok(())
    }
}
