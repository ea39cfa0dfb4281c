"""A plain hand-written numba loop of the hover-and-step case: a yardstick for rotorlab's kernel.

What a careful user would write for this one flight without rotorlab: one
``@njit(parallel=True)`` function, a ``prange`` loop over the vehicles (numba's threads on
every core), each vehicle's state in a small array allocated once and the arithmetic on
scalars, RK4 with four calls of a derivative function, ``np.sin`` / ``np.cos`` from the C
library, the Quad-Sim PID and its throttle chain written out for this vehicle. It flies the
same physics as rotorlab's body model with the same numbers: quadsim-plus (mass, inertia,
mixers, throttle fit, motor lag, rotor inertia), the kit's gains, the case's steps, and
only the final state kept. :func:`agreement` flies one vehicle through both and returns the
largest difference of their final states, which bench_batch prints before the timings, so
that the ratio is known to compare the same flight.

Unlike the peers it needs nothing but numba: bench_batch runs it with ``--peers auto`` (the
default) and ``--peers plain-numba``.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numba
import numpy as np
from batch_common import DT_S, Flight, Simulator, case_table
from numba import njit, prange

# indices of the parameter vector (plain numbers, this file's own)
MASS, G, TAU, J_TP, CR, B, CUTOFF, WMIN, WMAX, HOVER, ARM = range(11)
DRAG = 11  # 6 coefficients
J = 17  # 9 entries, row-major
JINV = 26  # 9
MIX = 35  # 16, row-major: [U1 U2 U3 U4] = MIX [Omega_i^2]
THRMIX = 51  # 16, row-major: % throttle = THRMIX [Z, roll, pitch, yaw]
SPIN = 67  # 4
GAINS = 71  # 4 loops (roll, pitch, yaw, altitude) x (kp, ki, kd, integrator limit)
N_PARAMS = 87


def parameters(scenario: Any) -> np.ndarray:
    """The plain parameter vector of a parsed hover-and-step scenario (rotorlab.scenario)."""
    from rotorlab.control.gains.quadsim_pid import QUADSIM_GAINS

    v = scenario.vehicle
    p = np.zeros(N_PARAMS)
    p[MASS], p[G], p[TAU] = v.mass_kg, v.gravity_m_s2, v.motor_time_constant_s
    p[J_TP] = v.rotor_inertia_kg_m2 if scenario.gyroscopic else 0.0
    p[CR], p[B], p[CUTOFF] = v.throttle_slope, v.throttle_offset, v.cutoff_throttle_pct
    p[WMIN], p[WMAX], p[HOVER], p[ARM] = (
        v.min_speed_rad_s,
        v.max_speed_rad_s,
        v.hover_throttle_pct,
        v.arm_length_m,
    )
    if scenario.drag:
        p[DRAG : DRAG + 6] = v.drag
    p[J : J + 9] = np.asarray(v.inertia_kg_m2).ravel()
    p[JINV : JINV + 9] = np.linalg.inv(v.inertia_kg_m2).ravel()
    p[MIX : MIX + 16] = np.asarray(v.mixer).ravel()
    p[THRMIX : THRMIX + 16] = np.asarray(v.throttle_mixer).ravel()
    p[SPIN : SPIN + 4] = v.rotor_spin
    for loop, name in enumerate(("roll", "pitch", "yaw", "altitude")):
        gains = QUADSIM_GAINS[name]
        p[GAINS + 4 * loop : GAINS + 4 * loop + 4] = gains.kp, gains.ki, gains.kd, gains.integrator_limit
    return p


@njit(cache=True)
def derivative(x: np.ndarray, w_cmd: np.ndarray, p: np.ndarray, dx: np.ndarray) -> None:
    """dx/dt of the body-frame model into dx: x = (x y z, phi theta psi, u v w, p q r, Omega_1..4)."""
    sf, cf = np.sin(x[3]), np.cos(x[3])
    st, ct = np.sin(x[4]), np.cos(x[4])
    sp, cp = np.sin(x[5]), np.cos(x[5])
    r00, r01, r02 = cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf
    r10, r11, r12 = sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf
    r20, r21, r22 = -st, ct * sf, ct * cf
    u, v, w = x[6], x[7], x[8]
    wx, wy, wz = x[9], x[10], x[11]
    # rotor wrench [U1 U2 U3 U4] = MIX [Omega_i^2] and the net rotor speed
    u1 = u2 = u3 = u4 = obar = 0.0
    for i in range(4):
        om = x[12 + i]
        w2 = om * om
        u1 += p[MIX + i] * w2
        u2 += p[MIX + 4 + i] * w2
        u3 += p[MIX + 8 + i] * w2
        u4 += p[MIX + 12 + i] * w2
        obar += p[SPIN + i] * om
    # translation: world velocity, world force (gravity, drag), body acceleration
    xd = r00 * u + r01 * v + r02 * w
    yd = r10 * u + r11 * v + r12 * w
    zd = r20 * u + r21 * v + r22 * w
    m = p[MASS]
    fwx = -p[DRAG] * xd
    fwy = -p[DRAG + 1] * yd
    fwz = -m * p[G] - p[DRAG + 2] * zd
    dx[0], dx[1], dx[2] = xd, yd, zd
    dx[6] = (r00 * fwx + r10 * fwy + r20 * fwz) / m - (wy * w - wz * v)
    dx[7] = (r01 * fwx + r11 * fwy + r21 * fwz) / m - (wz * u - wx * w)
    dx[8] = (r02 * fwx + r12 * fwy + r22 * fwz + u1) / m - (wx * v - wy * u)
    # attitude kinematics
    tt = st / ct
    dx[3] = wx + sf * tt * wy + cf * tt * wz
    dx[4] = cf * wy - sf * wz
    dx[5] = (sf * wy + cf * wz) / ct
    # rotation: rotor torques, gyroscopic torque, drag, J omega_dot = tau - omega x J omega
    h = p[J_TP] * obar
    tx = u2 - wy * h - p[DRAG + 3] * p[ARM] * wx
    ty = u3 + wx * h - p[DRAG + 4] * p[ARM] * wy
    tz = u4 - p[DRAG + 5] * wz
    hx = p[J] * wx + p[J + 1] * wy + p[J + 2] * wz
    hy = p[J + 3] * wx + p[J + 4] * wy + p[J + 5] * wz
    hz = p[J + 6] * wx + p[J + 7] * wy + p[J + 8] * wz
    tx -= wy * hz - wz * hy
    ty -= wz * hx - wx * hz
    tz -= wx * hy - wy * hx
    dx[9] = p[JINV] * tx + p[JINV + 1] * ty + p[JINV + 2] * tz
    dx[10] = p[JINV + 3] * tx + p[JINV + 4] * ty + p[JINV + 5] * tz
    dx[11] = p[JINV + 6] * tx + p[JINV + 7] * ty + p[JINV + 8] * tz
    # motor lag
    for i in range(4):
        dx[12 + i] = (w_cmd[i] - x[12 + i]) / p[TAU]


@njit(cache=True)
def _loop(error: float, rate: float, integ: np.ndarray, k: int, p: np.ndarray, dt: float) -> float:
    """PID loop k: kp e + ki int(e) - kd rate, its integral in integ[k] advanced and clamped."""
    g = GAINS + 4 * k
    integ[k] = min(max(integ[k] + error * dt, -p[g + 3]), p[g + 3])
    return p[g] * error + p[g + 1] * integ[k] - p[g + 2] * rate


@njit(cache=True)
def control(x: np.ndarray, ref: np.ndarray, integ: np.ndarray, p: np.ndarray, dt: float,
            w_cmd: np.ndarray) -> None:  # fmt: skip
    """The kit's PID (roll, pitch, yaw, altitude, % throttle) and throttle chain: rotor speed
    commands w_cmd [rad/s] for the references ref = (phi*, theta*, psi* [rad], z* [m])."""
    sf, cf = np.sin(x[3]), np.cos(x[3])
    st, ct = np.sin(x[4]), np.cos(x[4])
    zdot = -st * x[6] + ct * sf * x[7] + ct * cf * x[8]
    e_yaw = ref[2] - x[5] + np.pi
    e_yaw = e_yaw - 2.0 * np.pi * np.floor(e_yaw / (2.0 * np.pi)) - np.pi
    o_roll = _loop(ref[0] - x[3], x[9], integ, 0, p, dt)
    o_pitch = _loop(ref[1] - x[4], x[10], integ, 1, p, dt)
    o_yaw = _loop(e_yaw, x[11], integ, 2, p, dt)
    o_z = _loop(ref[3] - x[2], zdot, integ, 3, p, dt) + p[HOVER]
    for i in range(4):
        t = THRMIX + 4 * i
        cmd = p[t] * o_z + p[t + 1] * o_roll + p[t + 2] * o_pitch + p[t + 3] * o_yaw
        thr = min(max(cmd, 0.0), 100.0)
        om = min(max(p[CR] * thr + p[B], p[WMIN]), p[WMAX])
        w_cmd[i] = om if thr >= p[CUTOFF] else 0.0


@njit(cache=True, parallel=True)
def fly(x0: np.ndarray, p: np.ndarray, refs: np.ndarray, dt: float, n_steps: int, x_end: np.ndarray) -> None:
    """N vehicles (x0 (N, 16)) for n_steps of RK4 at dt [s], the PID at every step on the
    references refs (n_steps, 4); the final states into x_end (N, 16)."""
    for n in prange(x0.shape[0]):
        x = x0[n].copy()
        integ = np.zeros(4)
        w_cmd = np.zeros(4)
        k1, k2, k3, k4, xs = np.empty(16), np.empty(16), np.empty(16), np.empty(16), np.empty(16)
        for step in range(n_steps):
            control(x, refs[step], integ, p, dt, w_cmd)
            derivative(x, w_cmd, p, k1)
            for i in range(16):
                xs[i] = x[i] + 0.5 * dt * k1[i]
            derivative(xs, w_cmd, p, k2)
            for i in range(16):
                xs[i] = x[i] + 0.5 * dt * k2[i]
            derivative(xs, w_cmd, p, k3)
            for i in range(16):
                xs[i] = x[i] + dt * k3[i]
            derivative(xs, w_cmd, p, k4)
            for i in range(16):
                x[i] = x[i] + dt * (k1[i] / 6.0 + k2[i] / 3.0 + k3[i] / 3.0 + k4[i] / 6.0)
        x_end[n] = x


def inputs(scenario: Any, n_steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x0 (16,), parameters, references (n_steps, 4)) of the scenario."""
    x0 = np.concatenate([scenario.x0, scenario.rotor0_rad_s])
    t = np.arange(n_steps) * scenario.dt_s * scenario.ctrl_every
    refs = np.stack([signal.sample(t) for signal in scenario.commands], axis=1)
    return x0, parameters(scenario), np.ascontiguousarray(refs)


def agreement(duration_s: float) -> float:
    """The largest difference of the 12 final states [m, rad, m/s, rad/s] of one vehicle
    flown by :func:`fly` and by rotorlab."""
    from rotorlab.scenario.build import parse_scenario
    from rotorlab.sim.simulate import simulate

    scenario = parse_scenario(case_table(duration_s, 1), "hover_and_step.toml")
    x0, p, refs = inputs(scenario, scenario.n_steps)
    x_end = np.empty((1, 16))
    fly(x0[None, :], p, refs, scenario.dt_s, scenario.n_steps, x_end)
    result = simulate(scenario)
    return float(np.max(np.abs(x_end[0, :12] - result.state[-1])))


def plain_numba_simulator(n_steps: int) -> Simulator:
    """The hand-written loop above, as a peer of bench_batch."""
    from rotorlab.scenario.build import parse_scenario

    duration_s = n_steps * DT_S
    scenario = parse_scenario(case_table(duration_s, 100), "hover_and_step.toml")
    x0, p, refs = inputs(scenario, n_steps)
    t0 = time.perf_counter()
    difference = agreement(duration_s)
    print(
        f"  plain-numba: its final state differs from rotorlab's by {difference:.1e} at most "
        f"(one vehicle; {time.perf_counter() - t0:.1f} s to compile or load)"
    )

    def build(n: int) -> Flight:
        starts = np.ascontiguousarray(np.broadcast_to(x0, (n, 16)))
        x_end = np.empty((n, 16))

        def run(steps: int) -> np.ndarray:
            fly(starts, p, refs, DT_S, steps, x_end)
            return x_end

        def summary(x: np.ndarray) -> tuple[float, float, int]:
            return float(x[0, 2]), math.degrees(x[0, 3]), int(np.isfinite(x).all(axis=1).sum())

        return Flight(run=run, summary=summary)

    what = (
        "a plain hand-written numba loop of the same flight (benchmarks/plain_numba.py): "
        f"prange over the vehicles ({numba.get_num_threads()} threads), RK4, np.sin/np.cos, "
        "the PID written out, float64"
    )
    return Simulator("plain-numba", what, build)
