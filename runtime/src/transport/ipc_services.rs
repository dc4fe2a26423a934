//! The services of an iceoryx2 run: the channel names under
//! [`SERVICE_ROOT`], and the settings every pub/sub and event service is
//! created with (docs/wire-contract.md's services table is generated from
//! these).

use iceoryx2::prelude::*;

/// Every service name is this plus the channel (`finepoint/sensors`, …),
/// under the run's prefix.
pub const SERVICE_ROOT: &str = "finepoint/";

/// The channels of a run.
pub mod channel {
    /// SensorSample, scheduler → estimator.
    pub const SENSORS: &str = "sensors";
    /// Estimate, estimator → controller and scheduler.
    pub const ESTIMATE: &str = "estimate";
    /// Command, controller → scheduler.
    pub const COMMAND: &str = "command";
    /// Hello, an external node → scheduler (the handshake).
    pub const HELLO: &str = "hello";
    /// HelloReply, scheduler → an external node (the handshake's answer).
    pub const HELLO_REPLY: &str = "hello_reply";
}

/// The settings every pub/sub service of a run is created with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PubSubQos {
    /// Samples a new subscriber receives from before it connected.
    pub history_size: usize,
    /// The largest receive buffer a subscriber may ask for.
    pub subscriber_max_buffer_size: usize,
    /// Subscribers at most.
    pub max_subscribers: usize,
    /// Publishers at most: `estimate` has two of its own (the estimator and
    /// the scheduler's stop), and a third lets a wrong external estimator
    /// open its port and be refused by name at its Hello.
    pub max_publishers: usize,
    /// The receive buffer finepoint's own subscribers ask for.
    pub subscriber_buffer_size: usize,
}

/// The settings of every pub/sub service (QoS).
pub const PUBSUB_QOS: PubSubQos = PubSubQos {
    history_size: 0,
    subscriber_max_buffer_size: 64,
    max_subscribers: 4,
    max_publishers: 3,
    subscriber_buffer_size: 64,
};

/// The event id every notifier sends after each sample.
pub const EVENT_ID: usize = 0;

/// The settings every event service of a run has: iceoryx2's defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSettings {
    /// Listeners at most.
    pub max_listeners: usize,
    /// Notifiers at most.
    pub max_notifiers: usize,
    /// The largest event id.
    pub event_id_max_value: usize,
}

/// The settings of every event service (`Config::default()`'s, untouched).
pub fn event_settings() -> EventSettings {
    let e = Config::default().defaults.event;
    EventSettings { max_listeners: e.max_listeners, max_notifiers: e.max_notifiers, event_id_max_value: e.event_id_max_value }
}
