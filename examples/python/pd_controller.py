#!/usr/bin/env python3
"""A PD attitude controller with feed-forward of the estimated disturbance,
serving as finepoint's controller over the documented wire contract
(docs/wire-contract.md), with only the `iceoryx2` package (0.10.0) and
ctypes mirrors of the messages.

    finepoint run configs/paper-demo.toml --external controller
    # then, in another shell, with the environment it prints:
    env FINEPOINT_PREFIX=… … python3 examples/python/pd_controller.py

Law, per tick k, from the Estimate of tick k (body frame):
    θ = rotation vector of q_rn* ⊗ q̂_bn (shortest way)
    u = −J (ωn² θ + 2 ζ ωn ω̂) − (τ̂ + τ̂̇ T/2),   |u_i| ≤ τ_max
J, T, q_rn and τ_max come from the environment the scheduler prints (the
flight model's values, never the plant's truth); ωn and ζ from
FINEPOINT_PD_WN_RAD_S (default 0.5) and FINEPOINT_PD_ZETA (default 0.9).
"""

import ctypes
import math
import os
import sys

import iceoryx2 as iox2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import finepoint_wire as fw  # noqa: E402

IDLE_LIMIT_S = 60.0
SLICE = iox2.Duration.from_millis(100)


def env_floats(name, n):
    v = [float(x) for x in os.environ[name].split(",")]
    if len(v) != n:
        raise SystemExit(f"{name}: expected {n} comma-separated numbers, got {len(v)}")
    return v


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def attitude_error_rad(q_rn, q_bn):
    """Rotation vector of q_rn* ⊗ q_bn, the short way round."""
    w, x, y, z = quat_mul((q_rn[0], -q_rn[1], -q_rn[2], -q_rn[3]), q_bn)
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-300:
        return [0.0, 0.0, 0.0]
    angle = 2.0 * math.atan2(s, w)
    return [angle * c / s for c in (x, y, z)]


class PdLaw:
    def __init__(self):
        self.period_s = float(os.environ["FINEPOINT_PERIOD_S"])
        self.q_rn = env_floats("FINEPOINT_TARGET_Q_RN", 4)
        j = env_floats("FINEPOINT_INERTIA_B_KG_M2", 9)
        self.j = [j[0:3], j[3:6], j[6:9]]
        self.tau_max = float(os.environ["FINEPOINT_TORQUE_LIMIT_NM"])
        wn = float(os.environ.get("FINEPOINT_PD_WN_RAD_S", "0.5"))
        zeta = float(os.environ.get("FINEPOINT_PD_ZETA", "0.9"))
        self.kp, self.kd = wn * wn, 2.0 * zeta * wn

    def torque(self, e):
        theta = attitude_error_rad(self.q_rn, list(e.q_bn))
        acc = [-(self.kp * theta[i] + self.kd * e.omega_b_rad_s[i]) for i in range(3)]
        u = []
        for i in range(3):
            ff = e.torque_b_nm[i] + e.torque_rate_b_nm_s[i] * 0.5 * self.period_s
            ui = sum(self.j[i][k] * acc[k] for k in range(3)) - ff
            u.append(max(-self.tau_max, min(self.tau_max, ui)))
        return u


def main():
    prefix = os.environ.get("FINEPOINT_PREFIX")
    if not prefix:
        raise SystemExit("FINEPOINT_PREFIX is not set: start `finepoint run … --external controller` and use what it prints")
    scheduler_pid = int(os.environ.get("FINEPOINT_SCHEDULER_PID", "0"))
    law = PdLaw()
    node = fw.open_node(prefix, "controller")

    # 1. Say hello first, so that a mismatched mirror is refused by name.
    hello_pubsub, hello_event = fw.open_channel(node, "hello", fw.Hello)
    hello_pub = hello_pubsub.publisher_builder().create()
    hello_notifier = hello_event.notifier_builder().create()
    sample = hello_pub.loan_uninit()
    hello = fw.make_hello(fw.ROLE_CONTROLLER, fw.Estimate, fw.Command)
    hello.publish_mono_ns = fw.monotonic_ns()
    sample.write_payload(hello).send()
    hello_notifier.notify()

    # 2. Open the data ports; the run starts once they are connected.
    est_pubsub, est_event = fw.open_channel(node, "estimate", fw.Estimate)
    cmd_pubsub, cmd_event = fw.open_channel(node, "command", fw.Command)
    subscriber = est_pubsub.subscriber_builder().create()
    listener = est_event.listener_builder().create()
    publisher = cmd_pubsub.publisher_builder().create()
    notifier = cmd_event.notifier_builder().create()

    def publish(fill):
        s = publisher.loan_uninit()
        cmd = s.payload().contents  # the loaned shared-memory sample, written in place
        ctypes.memset(ctypes.addressof(cmd), 0, ctypes.sizeof(cmd))
        fill(cmd)
        cmd.publish_mono_ns = fw.monotonic_ns()
        s.assume_init().send()
        notifier.notify()

    handled, idle_s = 0, 0.0
    while True:
        listener.timed_wait(SLICE)
        got = False
        while True:
            s = subscriber.receive()
            if s is None:
                break
            got = True
            rx_ns = fw.monotonic_ns()
            e = fw.Estimate.from_buffer_copy(s.payload().contents)
            s.delete()
            if e.tick == fw.STOP_TICK:
                publish(lambda c: setattr(c, "tick", fw.STOP_TICK))
                print(f"pd_controller: stop after {handled} ticks", file=sys.stderr)
                return 0

            def fill(c, e=e, rx_ns=rx_ns):
                c.tick, c.t_ns, c.received_mono_ns = e.tick, e.t_ns, rx_ns
                if e.valid == 0:
                    c.status = fw.STATUS_NO_ESTIMATE
                else:
                    t0 = fw.monotonic_ns()
                    c.torque_b_nm[:] = law.torque(e)
                    c.solve_ns = fw.monotonic_ns() - t0
                    c.status = fw.STATUS_LQR  # a fixed law, no QP
                c.compute_ns = fw.monotonic_ns() - rx_ns

            publish(fill)
            handled += 1
        idle_s = 0.0 if got else idle_s + 0.1
        if scheduler_pid and not os.path.exists(f"/proc/{scheduler_pid}"):
            print("pd_controller: the scheduler is gone (did it refuse this node? see its message)", file=sys.stderr)
            # Its prefix, with our ports' files, is already removed: skip the
            # iceoryx2 destructors, which would only complain about that.
            os._exit(1)
        if idle_s > IDLE_LIMIT_S:
            print(f"pd_controller: no estimate for {IDLE_LIMIT_S} s", file=sys.stderr)
            return 1


if __name__ == "__main__":
    sys.exit(main())
