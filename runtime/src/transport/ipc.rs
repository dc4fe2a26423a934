//! iceoryx2 transport (0.10, pinned): each channel is a pub/sub service
//! paired with an event service of the same name. A publisher loans a
//! sample and zeroes it; `publish_with` builds the message in it, in shared
//! memory (the nodes' outputs, from `run_node`), while `publish(&msg)` (the
//! scheduler's sensor sample, made before the release) copies a finished
//! message into it once; the stamp is written in the sample, then it is sent
//! and the listener notified. A subscriber
//! looks for a sample first and, when there is none, sleeps on its listener
//! (`Listener::timed_wait`, which drains every pending notification) until
//! notified; the receiving node computes from the sample in shared memory.
//! A subscriber has one listener and nothing else to wait on, so it waits
//! on the listener itself: iceoryx2 0.10's `WaitSet` (a multiplexer) would
//! add an epoll round and allocate two `Vec`s per wake-up (waitset.rs:941,
//! :624). What is left on the tick path is iceoryx2's own allocation per
//! loan (48 bytes, `ChunkMutSharedState::new`; see tests/alloc_free_tick.rs).
//! Nodes never install signal handlers (the runtime handles SIGINT/SIGTERM). Every run lives under its own
//! `config.global.prefix`, built from `Config::default()` so no config file
//! from the working directory or home is read ([`run_config`], in
//! `ipc_config.rs` with the process's global config).
//! The channel names and the services' settings are in `ipc_services.rs`.

use super::{monotonic_ns, Publisher, Stamped, Subscriber, TransportError};
use bytemuck::Zeroable;
use iceoryx2::port::listener::{Listener, ListenerWaitError};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher as IoxPublisher;
use iceoryx2::port::subscriber::Subscriber as IoxSubscriber;
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::publish_subscribe::{PublishSubscribeOpenError, PublishSubscribeOpenOrCreateError};
use std::fmt::Debug;
use std::time::{Duration, Instant};

pub use super::ipc_config::{run_config, settle_global_config};

type PubSubFactory<T> = iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>;
type EventFactory = iceoryx2::service::port_factory::event::PortFactory<ipc::Service>;

pub use super::ipc_services::{channel, event_settings, EventSettings, PubSubQos, EVENT_ID, PUBSUB_QOS, SERVICE_ROOT};

/// The message for a service whose payload type differs from `T`: the
/// channel, the expected and the offered type name, size and alignment.
fn incompatible_types<T: ZeroCopySend>(config: &Config, name: &ServiceName, channel: &str) -> String {
    use iceoryx2::service::Service as _;
    // SAFETY: type_name only returns the name given by #[type_name]; it has no preconditions.
    let expected =
        format!("{} ({} bytes, alignment {})", unsafe { <T as ZeroCopySend>::type_name() }, size_of::<T>(), align_of::<T>());
    let offered = match ipc::Service::details(name, config, MessagingPattern::PublishSubscribe) {
        Ok(Some(d)) => {
            let p = &d.static_details.publish_subscribe().message_type_details().payload;
            format!("{} ({} bytes, alignment {})", p.type_name(), p.size(), p.alignment())
        }
        _ => "a type that could not be read back".to_string(),
    };
    format!("channel `{channel}`: incompatible message types: finepoint expects {expected}, the service carries {offered} (see docs/wire-contract.md)")
}

/// How a subscriber waits for the next message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitStrategy {
    /// Sleep on the listener (`Listener::timed_wait`) until notified (default: no busy loop).
    Block,
    /// Poll for up to this long, then sleep (for dedicated cores).
    SpinThenBlock(Duration),
}

impl WaitStrategy {
    /// `Block` for 0, else spin that many µs before blocking (the CLI's `--spin-us`).
    pub fn from_spin_us(spin_us: u64) -> Self {
        if spin_us == 0 {
            WaitStrategy::Block
        } else {
            WaitStrategy::SpinThenBlock(Duration::from_micros(spin_us))
        }
    }
}

/// One process's iceoryx2 node under a run's prefix.
pub struct IpcNode {
    node: Node<ipc::Service>,
}

fn err(what: &str, e: impl Debug) -> TransportError {
    TransportError::Ipc(format!("{what}: {e:?}"))
}

impl IpcNode {
    /// Create this process's node (signal handling disabled).
    pub fn new(prefix: &str, name: &str) -> Result<Self, TransportError> {
        let config = run_config(prefix)?;
        let node_name = NodeName::new(name).map_err(|e| err("invalid node name", e))?;
        let node = NodeBuilder::new()
            .name(&node_name)
            .config(&config)
            .signal_handling_mode(SignalHandlingMode::Disabled)
            .create::<ipc::Service>()
            .map_err(|e| err("cannot create iceoryx2 node", e))?;
        Ok(Self { node })
    }

    /// The iceoryx2 node.
    pub fn node(&self) -> &Node<ipc::Service> {
        &self.node
    }

    /// The iceoryx2 service name of `channel`: [`SERVICE_ROOT`] + channel.
    pub fn service_name(channel: &str) -> Result<ServiceName, TransportError> {
        ServiceName::new(&format!("{SERVICE_ROOT}{channel}")).map_err(|e| err("invalid service name", e))
    }

    /// The pub/sub service of `channel` and its paired event service.
    fn services<T: ZeroCopySend + Debug + Copy + 'static>(
        &self,
        channel: &str,
    ) -> Result<(PubSubFactory<T>, EventFactory), TransportError> {
        let name = Self::service_name(channel)?;
        let q = PUBSUB_QOS;
        let pubsub = self
            .node
            .service_builder(&name)
            .publish_subscribe::<T>()
            .history_size(q.history_size)
            .subscriber_max_buffer_size(q.subscriber_max_buffer_size)
            .max_subscribers(q.max_subscribers)
            .max_publishers(q.max_publishers)
            .open_or_create()
            .map_err(|e| match e {
                PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(PublishSubscribeOpenError::IncompatibleTypes) => {
                    TransportError::Ipc(incompatible_types::<T>(self.node.config(), &name, channel))
                }
                e => err("cannot open pub/sub service", e),
            })?;
        let event = self.node.service_builder(&name).event().open_or_create().map_err(|e| err("cannot open event service", e))?;
        Ok((pubsub, event))
    }

    /// How many publishers and subscribers `channel` has right now (the
    /// handshake's "are the external node's ports connected").
    pub fn connections<T: ZeroCopySend + Debug + Copy + 'static>(&self, channel: &str) -> Result<(usize, usize), TransportError> {
        use iceoryx2::service::port_factory::PortFactory as _;
        let (pubsub, _) = self.services::<T>(channel)?;
        let d = pubsub.dynamic_config();
        Ok((d.number_of_publishers(), d.number_of_subscribers()))
    }

    /// A publisher (and its notifier) on `channel`.
    pub fn publisher<T: ZeroCopySend + Debug + Copy + 'static>(
        &self,
        channel: &'static str,
    ) -> Result<IpcPublisher<T>, TransportError> {
        let (pubsub, event) = self.services::<T>(channel)?;
        let publisher = pubsub.publisher_builder().create().map_err(|e| err("cannot create publisher", e))?;
        let notifier = event
            .notifier_builder()
            .default_event_id(EventId::new(EVENT_ID))
            .create()
            .map_err(|e| err("cannot create notifier", e))?;
        publisher.update_connections().map_err(|e| err("cannot connect publisher", e))?;
        Ok(IpcPublisher { channel, publisher, notifier })
    }

    /// A subscriber (and its listener) on `channel`.
    pub fn subscriber<T: ZeroCopySend + Debug + Copy + 'static>(
        &self,
        channel: &'static str,
        wait: WaitStrategy,
    ) -> Result<IpcSubscriber<T>, TransportError> {
        let (pubsub, event) = self.services::<T>(channel)?;
        let subscriber = pubsub
            .subscriber_builder()
            .buffer_size(PUBSUB_QOS.subscriber_buffer_size)
            .create()
            .map_err(|e| err("cannot create subscriber", e))?;
        let listener = event.listener_builder().create().map_err(|e| err("cannot create listener", e))?;
        Ok(IpcSubscriber { channel, subscriber, listener, wait })
    }
}

/// Sending half of an iceoryx2 channel.
pub struct IpcPublisher<T: ZeroCopySend + Debug + 'static> {
    channel: &'static str,
    publisher: IoxPublisher<ipc::Service, T, ()>,
    notifier: Notifier<ipc::Service>,
}

impl<T: ZeroCopySend + Debug + Copy + Stamped + Zeroable + 'static> IpcPublisher<T> {
    /// Loan a sample, let `fill` write the message into it in shared memory,
    /// stamp it there, send it and notify the listeners (unless `fill`
    /// returns false: then the sample is dropped unsent).
    fn send_in_place(&mut self, fill: impl FnOnce(&mut T) -> bool) -> Result<(), TransportError> {
        let mut sample = self.publisher.loan_uninit().map_err(|e| err(self.channel, e))?;
        let slot = sample.payload_mut().as_mut_ptr();
        // SAFETY: `slot` points to the loaned, properly aligned payload of
        // one `T` that only this sample owns; `T: Zeroable` makes all-zero
        // bytes a valid `T`, so after `write_bytes` the payload is initialised.
        let mut sample = unsafe {
            std::ptr::write_bytes(slot, 0, 1);
            sample.assume_init()
        };
        let msg = sample.payload_mut();
        if !fill(msg) {
            return Ok(()); // dropped unsent: the sample goes back to the pool
        }
        msg.stamp(monotonic_ns());
        let delivered = sample.send().map_err(|e| err(self.channel, e))?;
        if delivered == 0 {
            return Err(TransportError::Disconnected(self.channel));
        }
        self.notifier.notify().map_err(|e| err(self.channel, e))?;
        Ok(())
    }
}

impl<T: ZeroCopySend + Debug + Copy + Stamped + Zeroable + 'static> Publisher<T> for IpcPublisher<T> {
    fn publish(&mut self, msg: &T) -> Result<(), TransportError> {
        self.send_in_place(|slot| {
            *slot = *msg;
            true
        })
    }

    fn publish_with(&mut self, fill: &mut dyn FnMut(&mut T) -> bool) -> Result<(), TransportError> {
        self.send_in_place(fill)
    }
}

/// Receiving half of an iceoryx2 channel.
pub struct IpcSubscriber<T: ZeroCopySend + Debug + 'static> {
    channel: &'static str,
    subscriber: IoxSubscriber<ipc::Service, T, ()>,
    listener: Listener<ipc::Service>,
    wait: WaitStrategy,
}

impl<T: ZeroCopySend + Debug + Copy + 'static> IpcSubscriber<T> {
    /// Hand the next sample's payload, in shared memory, to `f` (taken once).
    fn try_take<R>(&self, f: &mut Option<impl FnOnce(&T) -> R>) -> Result<Option<R>, TransportError> {
        match self.subscriber.receive().map_err(|e| err(self.channel, e))? {
            Some(sample) => Ok(f.take().map(|f| f(sample.payload()))),
            None => Ok(None),
        }
    }

    fn wait_take<R>(&mut self, timeout: Duration, f: impl FnOnce(&T) -> R) -> Result<Option<R>, TransportError> {
        let start = Instant::now();
        let mut f = Some(f);
        if let WaitStrategy::SpinThenBlock(spin) = self.wait {
            while start.elapsed() < spin.min(timeout) {
                if let Some(r) = self.try_take(&mut f)? {
                    return Ok(Some(r));
                }
                std::hint::spin_loop();
            }
        }
        loop {
            // Data first: a notification is sent after its sample, so a
            // sample that is already there needs no wait at all.
            if let Some(r) = self.try_take(&mut f)? {
                return Ok(Some(r));
            }
            let left = timeout.saturating_sub(start.elapsed());
            if left.is_zero() {
                return Ok(None);
            }
            // Sleep until notified (or `left` passes); this drains every
            // pending notification, so a stale one only costs one more look.
            // A signal (SIGINT/SIGTERM) ends the wait with nothing: the
            // caller looks at its stop flag on every empty receive.
            match self.listener.timed_wait(|_| {}, left) {
                Ok(_) => {}
                Err(ListenerWaitError::InterruptSignal) => return Ok(None),
                Err(e) => return Err(err(self.channel, e)),
            }
        }
    }
}

impl<T: ZeroCopySend + Debug + Copy + 'static> Subscriber<T> for IpcSubscriber<T> {
    fn receive(&mut self, timeout: Duration) -> Result<Option<T>, TransportError> {
        self.wait_take(timeout, |m| *m)
    }

    fn receive_in_place<R>(&mut self, timeout: Duration, f: impl FnOnce(&T) -> R) -> Result<Option<R>, TransportError> {
        self.wait_take(timeout, f)
    }
}
