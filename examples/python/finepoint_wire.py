"""ctypes mirrors of finepoint's wire contract (docs/wire-contract.md).

Only the standard library and the `iceoryx2` PyPI package (0.10.0). Every
struct is `#[repr(C)]` on the Rust side with native endianness; the field
tables here are copied from the document, and `layout_hash` computes the
same FNV-1a hash finepoint computes from its Rust types, so a mirror that
reorders or retypes a field is refused at the handshake by name.
"""

import ctypes
import os
import sys

import iceoryx2 as iox2

u8, u32, u64, f64 = ctypes.c_uint8, ctypes.c_uint32, ctypes.c_uint64, ctypes.c_double

STOP_TICK = 2**64 - 1
"""`tick == u64::MAX` on a node's input: forward a stop message and exit."""

HELLO_MAGIC = int.from_bytes(b"FPHELLO1", "little")
REPLY_MAGIC = int.from_bytes(b"FPREPLY1", "little")
CONTRACT_VERSION = 4
ROLE_ESTIMATOR, ROLE_CONTROLLER = 1, 2
COMMAND_NONE, COMMAND_BODY_TORQUE, COMMAND_WHEELS = 0, 1, 2
COMMAND_MODES = {"body_torque": COMMAND_BODY_TORQUE, "wheels": COMMAND_WHEELS}
TYPE_NAME_BYTES = 64
REASON_BYTES = 512
SERVICE_ROOT = "finepoint/"
STATUS_LQR, STATUS_NO_ESTIMATE = 3, 5


class SensorSample(ctypes.Structure):
    """scheduler -> estimator, channel `sensors`."""

    _fields_ = [
        ("tick", u64),
        ("t_ns", u64),
        ("gyro_rad_s", f64 * 3),
        ("star_tracker_q_bn", f64 * 4),
        ("telescope_los_rad", f64 * 2),
        ("telescope_valid", u32),
        ("star_tracker_valid", u32),
        ("command_previous_b_nm", f64 * 3),
        ("command_current_b_nm", f64 * 3),
        ("command_switch_ns", u64),
        ("wheel_speed_rad_s", f64 * 4),
        ("magnetometer_b_t", f64 * 3),
        ("wheel_count", u32),
        ("magnetometer_valid", u32),
        ("publish_mono_ns", u64),
    ]

    @staticmethod
    def type_name():
        return "finepoint::SensorSample::v4"


class Estimate(ctypes.Structure):
    """estimator -> controller and scheduler, channel `estimate`."""

    _fields_ = [
        ("tick", u64),
        ("t_ns", u64),
        ("valid", u32),
        ("rejected", u32),
        ("q_bn", f64 * 4),
        ("omega_b_rad_s", f64 * 3),
        ("gyro_bias_rad_s", f64 * 3),
        ("torque_b_nm", f64 * 3),
        ("torque_rate_b_nm_s", f64 * 3),
        ("actuator_command_b_nm", f64 * 3),
        ("wheel_speed_rad_s", f64 * 4),
        ("magnetic_field_b_t", f64 * 3),
        ("wheel_count", u32),
        ("magnetic_field_valid", u32),
        ("torque_effectiveness", f64 * 9),
        ("star_tracker_alignment_rad", f64 * 3),
        ("star_tracker_alignment_sigma_rad", f64 * 3),
        ("covariance", f64 * 225),
        ("compute_ns", u64),
        ("received_mono_ns", u64),
        ("publish_mono_ns", u64),
    ]

    @staticmethod
    def type_name():
        return "finepoint::Estimate::v4"


def command_fields(broken=""):
    """Command's fields; `broken` deliberately breaks the mirror (for tests):
    "iterations-f32" retypes one field (same size), "extra-field" adds one."""
    iterations = ctypes.c_float if broken == "iterations-f32" else u32
    fields = [
        ("tick", u64),
        ("t_ns", u64),
        ("torque_b_nm", f64 * 3),
        ("iterations", iterations),
        ("status", u32),
        ("fallback", u32),
        ("reserved", u32),
        ("wheel_torque_nm", f64 * 4),
        ("dipole_b_am2", f64 * 3),
        ("solve_ns", u64),
        ("compute_ns", u64),
        ("received_mono_ns", u64),
        ("publish_mono_ns", u64),
    ]
    if broken == "extra-field":
        fields.append(("extra", u64))
    return fields


class Command(ctypes.Structure):
    """controller -> scheduler, channel `command`."""

    _fields_ = command_fields(os.environ.get("FINEPOINT_EXAMPLE_BREAK", ""))

    @staticmethod
    def type_name():
        return "finepoint::Command::v4"


class Hello(ctypes.Structure):
    """external node -> scheduler, channel `hello`: sent once, at start-up."""

    _fields_ = [
        ("magic", u64),
        ("contract_version", u32),
        ("role", u32),
        ("pid", u32),
        ("command_mode", u32),
        ("input_type_name", u8 * TYPE_NAME_BYTES),
        ("input_size", u64),
        ("input_alignment", u64),
        ("input_layout_hash", u64),
        ("output_type_name", u8 * TYPE_NAME_BYTES),
        ("output_size", u64),
        ("output_alignment", u64),
        ("output_layout_hash", u64),
        ("publish_mono_ns", u64),
    ]

    @staticmethod
    def type_name():
        return "finepoint::Hello::v4"


class HelloReply(ctypes.Structure):
    """scheduler -> external node, channel `hello_reply`: the answer to a Hello."""

    _fields_ = [
        ("magic", u64),
        ("contract_version", u32),
        ("accepted", u32),
        ("pid", u32),
        ("role", u32),
        ("command_mode", u32),
        ("actuator", u32),
        ("wheel_count", u32),
        ("magnetorquer", u32),
        ("period_s", f64),
        ("target_q_rn", f64 * 4),
        ("inertia_b_kg_m2", f64 * 9),
        ("torque_limit_nm", f64),
        ("wheel_axes_b", f64 * 12),
        ("wheel_inertia_kg_m2", f64),
        ("wheel_torque_limit_nm", f64),
        ("wheel_speed_limit_rad_s", f64),
        ("wheel_torque_lsb_nm", f64),
        ("wheel_viscous_nm_s_rad", f64),
        ("wheel_coulomb_nm", f64),
        ("wheel_coulomb_smoothing_rad_s", f64),
        ("dipole_limit_am2", f64 * 3),
        ("reason", u8 * REASON_BYTES),
        ("publish_mono_ns", u64),
    ]

    @staticmethod
    def type_name():
        return "finepoint::HelloReply::v4"

    def reason_text(self):
        return bytes(self.reason).split(b"\0", 1)[0].decode("utf-8", "replace")


_CODES = {u8: 1, u32: 2, u64: 3, f64: 4}


def layout_hash(cls):
    """FNV-1a 64 over the type name, size, alignment and every field's name,
    offset, element-type code and element count (docs/wire-contract.md)."""
    h = 0xCBF29CE484222325

    def feed(data):
        nonlocal h
        for b in data:
            h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF

    def feed_u64(v):
        feed(int(v).to_bytes(8, "little"))

    feed(cls.type_name().encode())
    feed(b"\0")
    feed_u64(ctypes.sizeof(cls))
    feed_u64(ctypes.alignment(cls))
    for name, ctype in cls._fields_:
        count, elem = 1, ctype
        while hasattr(elem, "_length_"):
            count, elem = count * elem._length_, elem._type_
        feed(name.encode())
        feed(b"\0")
        feed_u64(getattr(cls, name).offset)
        # A type the contract does not use gets a code it never uses.
        feed(bytes([_CODES.get(elem, 0x80 | ctypes.sizeof(elem))]))
        feed_u64(count)
    return h


def _name_bytes(s):
    b = s.encode()[:TYPE_NAME_BYTES]
    return (u8 * TYPE_NAME_BYTES)(*b)


def make_hello(role, input_cls, output_cls, command_mode=COMMAND_NONE):
    """The Hello of this process as `role` reading `input_cls`, writing
    `output_cls`; a controller says what it commands (`command_mode`)."""
    h = Hello()
    h.magic, h.contract_version, h.role, h.pid = HELLO_MAGIC, CONTRACT_VERSION, role, os.getpid()
    h.command_mode = command_mode
    h.input_type_name = _name_bytes(input_cls.type_name())
    h.input_size, h.input_alignment = ctypes.sizeof(input_cls), ctypes.alignment(input_cls)
    h.input_layout_hash = layout_hash(input_cls)
    h.output_type_name = _name_bytes(output_cls.type_name())
    h.output_size, h.output_alignment = ctypes.sizeof(output_cls), ctypes.alignment(output_cls)
    h.output_layout_hash = layout_hash(output_cls)
    return h


def open_node(prefix, name):
    """An iceoryx2 node under the run's prefix (signal handling left to us)."""
    cfg = iox2.config.default()
    cfg.global_cfg.prefix = iox2.FileName.new(prefix)
    return (
        iox2.NodeBuilder.new()
        .name(iox2.NodeName.new(name))
        .config(cfg)
        .signal_handling_mode(iox2.SignalHandlingMode.Disabled)
        .create(iox2.ServiceType.Ipc)
    )


def open_channel(node, channel, cls):
    """Open (never create) a channel's pub/sub service and its event service."""
    name = iox2.ServiceName.new(SERVICE_ROOT + channel)
    try:
        pubsub = node.service_builder(name).publish_subscribe(cls).open()
    except iox2.PublishSubscribeOpenError as e:
        raise SystemExit(
            f"channel `{channel}`: cannot open with {cls.type_name()} "
            f"({ctypes.sizeof(cls)} bytes, alignment {ctypes.alignment(cls)}): {e!r}"
        ) from e
    event = node.service_builder(name).event().open()
    return pubsub, event


def wait(listener, slice_):
    """Wait on `listener` up to `slice_`; True if woken by a notification.
    With signal handling disabled (as the contract asks) iceoryx2 raises
    ListenerWaitError (InterruptSignal) when any signal arrives: that is a
    wake-up, not a failure, so it is caught and the caller simply retries."""
    try:
        return bool(listener.timed_wait(slice_))
    except iox2.ListenerWaitError:
        return False


class Refused(Exception):
    """The scheduler refused this node's Hello; str() is its reason."""


def handshake(node, role, input_cls, output_cls, command_mode=COMMAND_NONE, timeout_s=30.0, scheduler_pid=0):
    """Say hello and wait for the scheduler's answer, before opening any data
    port. Returns (hello_publisher, reply): keep the publisher until the run
    ends (a sample lives in its publisher's memory). Raises Refused with the
    scheduler's reason, or SystemExit when no reply comes in `timeout_s` or
    the scheduler process is gone."""
    import time

    reply_pubsub, reply_event = open_channel(node, "hello_reply", HelloReply)
    replies = reply_pubsub.subscriber_builder().create()
    reply_listener = reply_event.listener_builder().create()
    hello_pubsub, hello_event = open_channel(node, "hello", Hello)
    hello_pub = hello_pubsub.publisher_builder().create()
    hello_notifier = hello_event.notifier_builder().create()
    sample = hello_pub.loan_uninit()
    hello = make_hello(role, input_cls, output_cls, command_mode)
    hello.publish_mono_ns = monotonic_ns()
    sample.write_payload(hello).send()
    hello_notifier.notify()
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        wait(reply_listener, iox2.Duration.from_millis(100))
        while True:
            s = replies.receive()
            if s is None:
                break
            r = HelloReply.from_buffer_copy(s.payload().contents)
            s.delete()
            if r.pid != os.getpid():
                continue  # the answer to another external node
            if r.accepted != 1:
                raise Refused(r.reason_text())
            return hello_pub, r
        if scheduler_pid and not os.path.exists(f"/proc/{scheduler_pid}"):
            raise SystemExit("the scheduler is gone before it answered this node's hello")
    raise SystemExit(f"no reply to this node's hello within {timeout_s} s")


def serve(name, node, role_channels, input_cls, output_cls, answer, scheduler_pid=0, idle_limit_s=60.0):
    """The node loop of an accepted node, after its handshake: open the
    input channel (subscriber + listener) and the output channel (publisher
    + notifier), then per input sample call `answer(inp, out, rx_ns)` with a
    copy of the input and the zeroed, loaned output sample (written in place
    in shared memory), stamp and send it. On the stop tick it forwards the
    stop and returns 0; it returns 1 when no input came for `idle_limit_s`,
    and leaves at once (os._exit: its files are gone) when the scheduler's
    process is."""
    in_channel, out_channel = role_channels
    in_pubsub, in_event = open_channel(node, in_channel, input_cls)
    out_pubsub, out_event = open_channel(node, out_channel, output_cls)
    subscriber = in_pubsub.subscriber_builder().create()
    listener = in_event.listener_builder().create()
    publisher = out_pubsub.publisher_builder().create()
    notifier = out_event.notifier_builder().create()

    def publish(fill):
        loaned = publisher.loan_uninit()
        out = loaned.payload().contents
        zero(out)
        fill(out)
        out.publish_mono_ns = monotonic_ns()
        loaned.assume_init().send()
        notifier.notify()

    handled, idle_s = 0, 0.0
    while True:
        wait(listener, iox2.Duration.from_millis(100))
        got = False
        while True:
            sample = subscriber.receive()
            if sample is None:
                break
            got = True
            rx_ns = monotonic_ns()
            inp = input_cls.from_buffer_copy(sample.payload().contents)
            sample.delete()
            if inp.tick == STOP_TICK:
                publish(lambda out: setattr(out, "tick", STOP_TICK))
                print(f"{name}: stop after {handled} ticks", file=sys.stderr)
                return 0
            publish(lambda out, inp=inp, rx_ns=rx_ns: answer(inp, out, rx_ns))
            handled += 1
        idle_s = 0.0 if got else idle_s + 0.1
        if scheduler_pid and not os.path.exists(f"/proc/{scheduler_pid}"):
            print(f"{name}: the scheduler is gone (did it refuse this node? see its message)", file=sys.stderr)
            # Its prefix, with our ports' files, is already removed: skip the
            # iceoryx2 destructors, which would only complain about that.
            os._exit(1)
        if idle_s > idle_limit_s:
            print(f"{name}: no input for {idle_limit_s} s", file=sys.stderr)
            return 1


def zero(struct):
    """Set every byte of a ctypes struct (e.g. a loaned sample) to 0."""
    ctypes.memset(ctypes.addressof(struct), 0, ctypes.sizeof(struct))


def monotonic_ns():
    """CLOCK_MONOTONIC, ns: the time base of every timing stamp."""
    import time

    return time.clock_gettime_ns(time.CLOCK_MONOTONIC)
