//! The estimator and controller as nodes: each turns its input message into
//! its output message with the component inside, the same code whichever
//! transport carries the messages. A message with `tick == STOP_TICK` asks
//! a node to forward it and stop.

mod controller;
mod deadline;
mod estimator;
mod run_loop;

pub use controller::ControllerNode;
pub use deadline::{MonotonicClock, SolveDeadline};
pub use estimator::{sensor_model, EstimatorNode};
pub use run_loop::{run_node, NodeError, NodeWatch, Ticked, NODE_SLICE};

/// The tick value that means "shut down".
pub const STOP_TICK: u64 = u64::MAX;

/// The test knob `[timing] controller_nan_at_tick`: the command of that tick
/// carries a NaN torque, as a numerically broken law would.
pub fn poison(command: &mut finepoint_msgs::Command, nan_at_tick: Option<u64>) {
    if nan_at_tick == Some(command.tick) {
        command.torque_b_nm[0] = f64::NAN;
    }
}
