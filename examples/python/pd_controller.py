#!/usr/bin/env python3
"""A PD attitude controller with feed-forward of the estimated disturbance,
serving as finepoint's controller over the documented wire contract
(docs/wire-contract.md), with only the `iceoryx2` package (0.10.0) and
ctypes mirrors of the messages.

    finepoint run configs/paper-demo.toml --external controller --external-env /tmp/fp.json
    # then, in another shell, with the environment it wrote (or printed):
    . /tmp/fp.sh && python3 examples/python/pd_controller.py

Law, per tick k, from the Estimate of tick k (body frame):
    θ = rotation vector of q_rn* ⊗ q̂_bn (shortest way)
    u = −J (ωn² θ + 2 ζ ωn ω̂) − (τ̂ + τ̂̇ T/2),   |u_i| ≤ τ_max
J, T, q_rn and τ_max come from the environment the scheduler prints (the
flight model's values, never the plant's truth); ωn and ζ from
FINEPOINT_PD_WN_RAD_S (default 0.5) and FINEPOINT_PD_ZETA (default 0.9).

What it commands follows FINEPOINT_EXTERNAL_COMMAND (the run's
`--external-command`): `body_torque` (the default; with reaction wheels
finepoint allocates u to the flight model's wheel set) or `wheels`, where
this node turns u into wheel motor torques itself from the wheel data the
environment gives (axes, rotor inertia, torque limit, friction law).
"""

import math
import os
import sys
import time


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import finepoint_wire as fw  # noqa: E402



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
        """The PD law's body torque u for Estimate `e`, N·m."""
        theta = attitude_error_rad(self.q_rn, list(e.q_bn))
        acc = [-(self.kp * theta[i] + self.kd * e.omega_b_rad_s[i]) for i in range(3)]
        u = []
        for i in range(3):
            ff = e.torque_b_nm[i] + e.torque_rate_b_nm_s[i] * 0.5 * self.period_s
            ui = sum(self.j[i][k] * acc[k] for k in range(3)) - ff
            u.append(max(-self.tau_max, min(self.tau_max, ui)))
        return u


class WheelAllocation:
    """`--external-command wheels`: u → wheel motor torques, the way the
    contract describes the wheels (the body feels −Σ τ_j a_j): the
    pseudo-inverse of A = [a_1 … a_n], the gyroscopic term ω̂ × h_w added to
    the torque the wheels must make, each motor command raised by the
    bearing friction at the measured speed and rounded to the drive's LSB;
    no null-space speed law, no momentum dumping."""

    def __init__(self):
        n = int(os.environ["FINEPOINT_WHEEL_COUNT"])
        a = env_floats("FINEPOINT_WHEEL_AXES_B", 3 * n)
        self.axes = [a[3 * j : 3 * j + 3] for j in range(n)]
        self.j_w = float(os.environ["FINEPOINT_WHEEL_INERTIA_KG_M2"])
        self.limit = float(os.environ["FINEPOINT_WHEEL_TORQUE_LIMIT_NM"])
        self.lsb = float(os.environ["FINEPOINT_WHEEL_TORQUE_LSB_NM"])
        self.c_v, self.tau_c, self.omega_s = env_floats("FINEPOINT_WHEEL_FRICTION", 3)
        # A⁺ = Aᵀ (A Aᵀ)⁻¹, A the 3×n matrix of spin axes.
        aat = [[sum(ax[r] * ax[c] for ax in self.axes) for c in range(3)] for r in range(3)]
        inv = inverse3(aat)
        self.pinv = [[sum(ax[k] * inv[k][r] for k in range(3)) for r in range(3)] for ax in self.axes]

    def quantize(self, t):
        """Clamped to the limit and rounded to the drive's LSB, as the wheel
        will round it: the torque reported is then the one that acts."""
        t = max(-self.limit, min(self.limit, t))
        if self.lsb > 0.0:
            top = math.floor(self.limit / self.lsb)
            t = max(-top, min(top, round(t / self.lsb))) * self.lsb
        return t

    def friction(self, speed):
        return -(self.c_v * speed + self.tau_c * math.tanh(speed / self.omega_s))

    def command(self, u, e, cmd):
        speeds = list(e.wheel_speed_rad_s)[: len(self.axes)]
        h_w = [sum(self.j_w * w * ax[i] for w, ax in zip(speeds, self.axes)) for i in range(3)]
        om = list(e.omega_b_rad_s)
        gyro = [om[1] * h_w[2] - om[2] * h_w[1], om[2] * h_w[0] - om[0] * h_w[2], om[0] * h_w[1] - om[1] * h_w[0]]
        want = [u[i] + gyro[i] for i in range(3)]
        achieved = [-g for g in gyro]
        for j, (ax, w) in enumerate(zip(self.axes, speeds)):
            tau = -sum(self.pinv[j][i] * want[i] for i in range(3))
            f = self.friction(w)
            tau_cmd = self.quantize(tau - f)
            cmd.wheel_torque_nm[j] = tau_cmd
            for i in range(3):
                achieved[i] -= ax[i] * (tau_cmd + f)
        # What the body is expected to feel: the estimator learns from it.
        cmd.torque_b_nm[:] = achieved


def inverse3(m):
    """The inverse of a 3×3 matrix (lists of rows)."""
    (a, b, c), (d, e, f), (g, h, i) = m
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    adj = [
        [e * i - f * h, c * h - b * i, b * f - c * e],
        [f * g - d * i, a * i - c * g, c * d - a * f],
        [d * h - e * g, b * g - a * h, a * e - b * d],
    ]
    return [[x / det for x in row] for row in adj]


def main():
    prefix = os.environ.get("FINEPOINT_PREFIX")
    if not prefix:
        raise SystemExit("FINEPOINT_PREFIX is not set: start `finepoint run … --external controller` and use what it prints")
    scheduler_pid = int(os.environ.get("FINEPOINT_SCHEDULER_PID", "0"))
    law = PdLaw()
    mode_name = os.environ.get("FINEPOINT_EXTERNAL_COMMAND", "body_torque")
    if mode_name not in fw.COMMAND_MODES:
        raise SystemExit(f"FINEPOINT_EXTERNAL_COMMAND={mode_name}: allowed are body_torque and wheels")
    wheels = WheelAllocation() if mode_name == "wheels" else None
    node = fw.open_node(prefix, "controller")

    # 1. Say hello and wait for the answer before opening any data port, so
    #    that a mismatched mirror is refused by name (and told so).
    try:
        _hello_pub, reply = fw.handshake(
            node, fw.ROLE_CONTROLLER, fw.Estimate, fw.Command, fw.COMMAND_MODES[mode_name], scheduler_pid=scheduler_pid
        )
    except fw.Refused as why:
        print(f"pd_controller: refused by the scheduler: {why}", file=sys.stderr)
        return 1
    print(f"pd_controller: accepted (pid {os.getpid()}, {mode_name})", file=sys.stderr, flush=True)
    if os.environ.get("FINEPOINT_EXAMPLE_BREAK") == "stall-after-hello":
        while True:  # for tests: accepted, then never connects (killed by the test)
            time.sleep(1.0)
    if reply.torque_limit_nm != law.tau_max:
        print(f"pd_controller: the reply's torque limit {reply.torque_limit_nm} differs from the environment's", file=sys.stderr)

    # 2. Open the data ports (the run starts once they are connected) and
    #    answer every Estimate with a Command, written in place.
    def answer(e, c, rx_ns):
        c.tick, c.t_ns, c.received_mono_ns = e.tick, e.t_ns, rx_ns
        if e.valid == 0:
            c.status = fw.STATUS_NO_ESTIMATE
        else:
            t0 = fw.monotonic_ns()
            u = law.torque(e)
            c.torque_b_nm[:] = u
            if wheels is not None and e.wheel_count > 0:
                wheels.command(u, e, c)
            c.solve_ns = fw.monotonic_ns() - t0
            c.status = fw.STATUS_LQR  # a fixed law, no QP
        c.compute_ns = fw.monotonic_ns() - rx_ns

    return fw.serve("pd_controller", node, ("estimate", "command"), fw.Estimate, fw.Command, answer, scheduler_pid)

if __name__ == "__main__":
    sys.exit(main())
