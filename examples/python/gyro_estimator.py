#!/usr/bin/env python3
"""A gyro-propagated attitude filter serving as finepoint's estimator over
the documented wire contract (docs/wire-contract.md), with only the
`iceoryx2` package (0.10.0) and ctypes mirrors of the messages.

    finepoint run configs/paper-demo.toml --external estimator --external-env /tmp/fp.json
    # then, in another shell:
    . /tmp/fp.sh && python3 examples/python/gyro_estimator.py

Per tick k, from the SensorSample of tick k (a complementary filter, not
a Kalman filter: fixed gains, no disturbance estimate):
    propagate   q̂ ← q̂ ⊗ exp(½ (ω̃ − b̂) T)     (mean of the last two gyro rates)
    telescope   δθ_y = r₁, δθ_z = −r₀          (r = measured − predicted angles)
    tracker     δθ   = rotation vector of q̂* ⊗ q̃_st  (roll only while the
                                                telescope sees the star)
    correct     q̂ ← q̂ ⊗ exp(½ Σ k δθ),  b̂ ← b̂ − k_b δθ_fine / T
δθ is the body-frame error, q_true = q̂ ⊗ δq(δθ) (Hamilton, scalar first).
The guide star is the target: its inertial direction is body +x of the
target attitude q_rn (FINEPOINT_TARGET_Q_RN). Gains: FINEPOINT_GE_K_TELESCOPE
(default 0.3), FINEPOINT_GE_K_TRACKER (0.02), FINEPOINT_GE_K_BIAS (0.01).
"""

import math
import os
import sys


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import finepoint_wire as fw  # noqa: E402
from pd_controller import attitude_error_rad, env_floats, quat_mul  # noqa: E402

ARCSEC = math.pi / 180.0 / 3600.0


def quat_from_rotvec(v):
    angle = math.sqrt(sum(c * c for c in v))
    if angle < 1e-300:
        return (1.0, 0.0, 0.0, 0.0)
    s = math.sin(0.5 * angle) / angle
    return (math.cos(0.5 * angle), v[0] * s, v[1] * s, v[2] * s)


def normalised(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def inertial_to_body(q_bn, v_n):
    """v_b = q_bn* ⊗ v_n ⊗ q_bn (q_bn takes body components to inertial)."""
    w, x, y, z = q_bn
    conj = (w, -x, -y, -z)
    r = quat_mul(quat_mul(conj, (0.0, *v_n)), q_bn)
    return r[1:]


class GyroFilter:
    def __init__(self):
        self.period_s = float(os.environ["FINEPOINT_PERIOD_S"])
        q_rn = env_floats("FINEPOINT_TARGET_Q_RN", 4)
        w, x, y, z = q_rn
        # Body +x of the target attitude, in inertial components.
        self.star_n = (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))
        self.k_tel = float(os.environ.get("FINEPOINT_GE_K_TELESCOPE", "0.3"))
        self.k_st = float(os.environ.get("FINEPOINT_GE_K_TRACKER", "0.02"))
        self.k_bias = float(os.environ.get("FINEPOINT_GE_K_BIAS", "0.01"))
        self.q = None
        self.bias = [0.0, 0.0, 0.0]
        self.last_gyro = None

    def step(self, s, e):
        """Update from SensorSample `s`, fill Estimate `e` (zeroed)."""
        gyro = list(s.gyro_rad_s)
        if self.q is None:
            if s.star_tracker_valid == 0:
                return  # not initialised: valid = 0
            self.q = tuple(s.star_tracker_q_bn)
        else:
            mean = [0.5 * (a + b) - c for a, b, c in zip(self.last_gyro, gyro, self.bias)]
            self.q = normalised(quat_mul(self.q, quat_from_rotvec([m * self.period_s for m in mean])))
            correction = [0.0, 0.0, 0.0]
            if s.telescope_valid:
                sb = inertial_to_body(self.q, self.star_n)
                pred = (math.atan2(sb[1], sb[0]), math.atan2(sb[2], sb[0]))
                r = [s.telescope_los_rad[0] - pred[0], s.telescope_los_rad[1] - pred[1]]
                fine = [0.0, r[1], -r[0]]
                correction = [self.k_tel * c for c in fine]
                self.bias = [b - self.k_bias * c / self.period_s for b, c in zip(self.bias, fine)]
            if s.star_tracker_valid:
                # With the star in the telescope the tracker gives roll only:
                # across the boresight its mounting error would pull q̂ off.
                d = attitude_error_rad(self.q, list(s.star_tracker_q_bn))
                axes = (1.0, 0.0, 0.0) if s.telescope_valid else (1.0, 1.0, 1.0)
                correction = [c + self.k_st * a * di for c, a, di in zip(correction, axes, d)]
            self.q = normalised(quat_mul(self.q, quat_from_rotvec(correction)))
        self.last_gyro = gyro
        e.valid = 1
        e.q_bn[:] = self.q
        e.omega_b_rad_s[:] = [g - b for g, b in zip(gyro, self.bias)]
        e.gyro_bias_rad_s[:] = self.bias
        # No disturbance estimate: torque_b_nm and its rate stay 0.
        e.actuator_command_b_nm[:] = list(s.command_current_b_nm)
        e.wheel_speed_rad_s[:] = list(s.wheel_speed_rad_s)
        e.wheel_count = s.wheel_count
        e.magnetic_field_b_t[:] = list(s.magnetometer_b_t)
        e.magnetic_field_valid = s.magnetometer_valid
        e.torque_effectiveness[:] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        # A nominal diagonal covariance (finepoint uses it only for NEES):
        # attitude and rate at the telescope's noise, bias, and wide torque
        # terms for the torque this filter does not estimate.
        sig = [0.5 * ARCSEC] * 3 + [1.0 * ARCSEC] * 3 + [1e-8] * 3 + [1e-6] * 3 + [1e-8] * 3
        for i, v in enumerate(sig):
            e.covariance[16 * i] = v * v


def main():
    prefix = os.environ.get("FINEPOINT_PREFIX")
    if not prefix:
        raise SystemExit("FINEPOINT_PREFIX is not set: start `finepoint run … --external estimator` and use what it prints")
    scheduler_pid = int(os.environ.get("FINEPOINT_SCHEDULER_PID", "0"))
    filt = GyroFilter()
    node = fw.open_node(prefix, "estimator")
    try:
        _hello_pub, _reply = fw.handshake(node, fw.ROLE_ESTIMATOR, fw.SensorSample, fw.Estimate, scheduler_pid=scheduler_pid)
    except fw.Refused as why:
        print(f"gyro_estimator: refused by the scheduler: {why}", file=sys.stderr)
        return 1

    def answer(s, e, rx_ns):
        e.tick, e.t_ns, e.received_mono_ns = s.tick, s.t_ns, rx_ns
        filt.step(s, e)
        e.compute_ns = fw.monotonic_ns() - rx_ns

    return fw.serve("gyro_estimator", node, ("sensors", "estimate"), fw.SensorSample, fw.Estimate, answer, scheduler_pid)

if __name__ == "__main__":
    sys.exit(main())
