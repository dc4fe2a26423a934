//! Direct calls: a trial's estimator and controller run on the scheduler's
//! own thread. Publishing a sensor sample calls the estimator node's
//! `handle`, then the controller node's `handle` on its estimate — the same
//! node code as the threaded and iceoryx2 transports, behind the scheduler's
//! ordinary ports, so a run's digest is the same over all three. No thread
//! wakes another: for campaigns, where trials already fill every core, this
//! removes the cross-thread hand-offs that dominate a tick.

use crate::nodes::{ControllerNode, EstimatorNode, NodeError, Ticked};
use crate::scenario::Scenario;
use crate::scheduler::{drive, DriveOptions, DriveOutcome, Mode, Ports, RunError, TickRecord};
use crate::transport::{monotonic_ns, Publisher, Stamped, Subscriber, TransportError};
use finepoint_msgs::{Command, Estimate, SensorSample};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;
use std::time::Duration;

/// What the nodes produced, waiting for the scheduler to read it.
#[derive(Default)]
struct Outbox {
    estimates: VecDeque<Estimate>,
    commands: VecDeque<Command>,
    /// The estimator's failure, reported instead of a transport error.
    failure: Option<String>,
}

/// The sensor "channel": calls both nodes in order.
struct Nodes {
    estimator: EstimatorNode,
    controller: ControllerNode,
    outbox: Rc<RefCell<Outbox>>,
}

impl Publisher<SensorSample> for Nodes {
    fn publish(&mut self, msg: &SensorSample) -> Result<(), TransportError> {
        if msg.tick() == SensorSample::stop().tick() {
            return Ok(());
        }
        let mut sample = *msg;
        sample.stamp(monotonic_ns());
        let mut estimate = match self.estimator.handle(&sample) {
            Ok(e) => e,
            Err(e) => {
                self.outbox.borrow_mut().failure = Some(e.to_string());
                return Err(TransportError::Disconnected("estimator"));
            }
        };
        estimate.set_input_received(monotonic_ns());
        estimate.stamp(monotonic_ns());
        let mut command = self.controller.handle(&estimate);
        command.set_input_received(monotonic_ns());
        command.stamp(monotonic_ns());
        let mut out = self.outbox.borrow_mut();
        out.estimates.push_back(estimate);
        out.commands.push_back(command);
        Ok(())
    }
}

/// The scheduler's view of one output queue.
struct Queue<T> {
    outbox: Rc<RefCell<Outbox>>,
    pick: fn(&mut Outbox) -> Option<T>,
}

impl<T> Subscriber<T> for Queue<T> {
    fn receive(&mut self, _timeout: Duration) -> Result<Option<T>, TransportError> {
        Ok((self.pick)(&mut self.outbox.borrow_mut()))
    }
}

/// Run `scn` in lockstep with its nodes called directly; `on_tick` sees
/// every tick; `stop` (SIGINT/SIGTERM) is looked at before each tick. A
/// failure part-way is in the outcome beside the ticks before it; a node
/// that cannot be built is an error.
pub fn run_direct(
    scn: &Scenario,
    stop: Option<&std::sync::atomic::AtomicBool>,
    on_tick: &mut dyn FnMut(&TickRecord) -> Result<(), RunError>,
) -> Result<DriveOutcome, RunError> {
    let outbox = Rc::new(RefCell::new(Outbox::default()));
    let mut nodes = Nodes {
        estimator: EstimatorNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?,
        controller: ControllerNode::from_scenario(scn).map_err(|e| RunError::Build(e.to_string()))?,
        outbox: Rc::clone(&outbox),
    };
    let mut estimates = Queue { outbox: Rc::clone(&outbox), pick: |o| o.estimates.pop_front() };
    let mut commands = Queue { outbox: Rc::clone(&outbox), pick: |o| o.commands.pop_front() };
    let mut alive = || Ok(());
    let ports = Ports {
        sensors: &mut nodes,
        estimates: &mut estimates,
        commands: &mut commands,
        liveness: &mut alive,
        stop,
        peer_timeout: scn.timing.peer_timeout(),
        allocation: None,
    };
    let mut outcome = drive(scn, DriveOptions { mode: Mode::Lockstep, on_tick }, ports);
    // A node's own failure explains the scheduler's view of it.
    if outcome.failure.is_some() {
        if let Some(message) = outbox.borrow_mut().failure.take() {
            outcome.failure = Some(RunError::Node(NodeError::Component { node: "estimator", message }));
        }
    }
    Ok(outcome)
}
