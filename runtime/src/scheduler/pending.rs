//! Finished ticks not yet handed on (paced mode). A tick whose command
//! missed its deadline, or whose estimate missed the scheduler's wait,
//! waits here with every tick behind it until what it missed arrives late
//! — the late command's stamps and the late estimate itself are then put
//! on it — or a later tick has both its messages: they come in tick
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

    /// Add a finished tick; hand on every tick that is now final. Messages
    /// come in tick order, so once a tick has everything it waited for,
    /// nothing more can come for any tick before it: those go too.
    pub fn push(&mut self, record: TickRecord) -> Result<(), RunError> {
        self.ticks.push_back(record);
        if let Some(last) = self.ticks.iter().rposition(settled) {
            for _ in 0..=last {
                self.emit_front()?;
            }
        }
        while self.ticks.len() > MAX_PENDING_TICKS {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::run::{execute, Transport};
    use crate::scheduler::Mode;

    #[test]
    fn a_tick_waits_for_its_late_estimate_and_then_holds_the_real_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/golden/paper-demo-60.toml");
        let mut scn = crate::scenario::load_scenario(path.as_ref()).unwrap();
        scn.clock.duration_s = 3.0;
        let records = execute(&scn, &Transport::Inproc, Mode::Lockstep).unwrap().records;
        let (real, mut missed, next) = (records[1].estimate, records[1], records[2]);
        missed.estimate = Estimate { tick: 1, ..Default::default() };
        missed.timing.missed = true;
        missed.timing.estimate_missing = true;
        let mut out = Vec::new();
        let mut sink = |r: &TickRecord| {
            out.push(*r);
            Ok(())
        };
        let mut p = Pending::new(&mut sink);
        p.push(records[0]).unwrap();
        p.push(missed).unwrap();
        assert_eq!(p.emitted, 1, "the tick waits for what it missed");
        p.take_late_estimates(&mut vec![real]);
        p.stamp_late_commands(&mut vec![Command { tick: 1, publish_mono_ns: 7, received_mono_ns: 5, ..Default::default() }]);
        p.push(next).unwrap();
        assert_eq!(p.emitted, 3);
        drop(p);
        let got = &out[1];
        assert!(got.timing.estimate_late && got.estimate == real, "the late estimate is the record's");
        assert_eq!((got.timing.late_command_received_mono_ns, got.timing.late_command_input_mono_ns), (7, 5));
    }
}
