"""Where a vehicle-step's time goes: the kernel's parts timed one by one, and whole-flight
variants of the hover-and-step case against its baseline, in one run.

Parts: each compiled block function of the flight (the demo shape's plant step from its
kernel module, rotorlab.dynamics, rotorlab.control) called in a compiled loop on a block of
``--lanes`` identical vehicles, in ns per vehicle (lane) per call, then per vehicle-step.
Inside the plant step, for reference: one derivative as a block function of its own (the
step inlines four), the vectorised sincos per angle (three a step: the first stage) and the
angle addition that gives the other three stages theirs (nine a step).
Variants: the whole kernel (rotorlab.sim.simulate.run_prepared, N vehicles) with one thing
changed: the Euler integrator, the PID at 100 Hz, recording every step or every 1000, no
controller, instantaneous motors, drag and a wind.

Speed is per CPU-second of this process as well as per wall second (the machine is
shared; CPU time moves less with the load). The load average is printed with the table.

Run: .venv/bin/python benchmarks/bench_costs.py [--n 2000] [--lanes 32] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_batch import case_table  # noqa: E402  (the hover-and-step case)


def _loadavg() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def part_costs(lanes: int, repeats: int) -> list[tuple[str, float, float]]:
    """(part, ns per lane per call, calls per vehicle-step) of the demo's block functions."""
    from rotorlab.control import quadsim_pid
    from rotorlab.dynamics import actuation, body
    from rotorlab.dynamics.trig import rotate_trig_array, sincos_array
    from rotorlab.layout import NC, ND, NR, NX, S_ATT
    from rotorlab.scenario.build import parse_scenario
    from rotorlab.sim import steps
    from rotorlab.sim.codegen import kernel_module
    from rotorlab.sim.pack import prepare

    sc = parse_scenario(case_table(1.0, 1000), "bench", Path("."))
    prep = prepare(sc)
    L = lanes
    X = np.ascontiguousarray(np.repeat(prep.x0[:, None], L, 1))
    X[S_ATT] += 0.1
    P = np.ascontiguousarray(np.repeat(prep.params[:, None], L, 1))
    G = np.ascontiguousarray(np.repeat(prep.gains[:, None], L, 1))
    U = np.full((4, L), 400.0)
    D = np.zeros((ND, L))
    K = np.zeros((NX, L))
    XT = np.zeros((NX, L))
    C = np.zeros((NC, L))
    REF = np.zeros((NR, L))
    I1, I2 = np.zeros((4, L)), np.zeros((4, L))
    REQ, ATT, THR = np.zeros((4, L)), np.zeros((4, L)), np.zeros((4, L))
    SAT = np.zeros((4, L), dtype=np.uint8)
    ST = np.zeros(L, dtype=np.int64)
    WIDE = np.zeros(L, dtype=np.int64)
    body.to_canonical(X, C)

    # arrays go in as arguments: globals of a compiled function would be read-only constants.
    # The timing loops are compiled as the kernel's own functions are (no aliasing, contraction,
    # 512-bit vectors preferred: rotorlab.dynamics.jit), since the block functions are inlined
    # into their callers and take the caller's settings there.
    njit = _as_block_functions

    @njit
    def t_deriv(n, X, U, P, D, K):
        for _ in range(n):
            body.derivative(X, U, P, D, K)

    plant_step = kernel_module("body", "quadsim-pid", "throttle", "rk4").plant_step

    @njit
    def t_plant(n, X, XT, U, P, D, WIDE):  # n steps from the same state (a flight would drift off)
        for _ in range(n):
            plant_step(X, XT, U, P, D, 1e-3, WIDE)

    @njit
    def t_canon(n, X, C):
        for _ in range(n):
            body.to_canonical(X, C)

    @njit
    def t_pid(n, C, REF, G, I1, I2, P, REQ, ATT):
        for _ in range(n):
            steps.copy(I1, I2)
            quadsim_pid.update(C, REF, G, I1, I2, P, 0.001, REQ, ATT)
            steps.copy(I2, I1)

    @njit
    def t_throttle(n, REQ, P, U, THR, SAT):
        for _ in range(n):
            actuation.throttle(REQ, P, U, THR, SAT)

    @njit
    def t_project(n, X, P):
        for _ in range(n):
            body.project(X, P)

    @njit
    def t_status(n, X, ST):
        for _ in range(n):
            body.status(X, ST)

    @njit
    def t_sincos(n, angles, s_out, c_out):
        for _ in range(n):
            sincos_array(angles, s_out, c_out)

    @njit
    def t_rotate(n, s_in, c_in, steps_in, s_out, c_out):
        for _ in range(n):
            rotate_trig_array(s_in, c_in, steps_in, s_out, c_out)

    angles = np.linspace(-1.0, 1.0, L)
    s_out, c_out = np.empty(L), np.empty(L)
    s_in, c_in, increments = np.sin(angles), np.cos(angles), np.linspace(-1e-3, 1e-3, L)
    parts = [
        ("plant step: RK4, its 4 derivatives in one lane loop", t_plant, (X, XT, U, P, D, WIDE), 1.0),
        ("one derivative alone (rigid body, motor lag, drag, gyro, dist.)", t_deriv, (X, U, P, D, K), 4.0),
        ("canonical state for the controller", t_canon, (X, C), 1.0),
        ("Quad-Sim PID at 1 kHz (4 loops + % mixer)", t_pid, (C, REF, G, I1, I2, P, REQ, ATT), 1.0),
        ("throttle -> rotor speed chain", t_throttle, (REQ, P, U, THR, SAT), 1.0),
        ("projection (quaternion norm, ground)", t_project, (X, P), 1.0),
        ("state check (finite, Euler singularity)", t_status, (X, ST), 1.0),
        ("trig: one sincos (3 per step: the plant step's first stage)", t_sincos,
         (angles, s_out, c_out), 3.0),
        ("trig: one angle addition (9 per step: the other stages)", t_rotate,
         (s_in, c_in, increments, s_out, c_out), 9.0),
    ]
    out = []
    n = max(1000, 400_000 // L)
    for name, fn, fargs, per_step in parts:
        fn(10, *fargs)
        best = min(_timed(lambda fn=fn, fargs=fargs: fn(n, *fargs)) for _ in range(repeats))
        out.append((name, best / n / L * 1e9, per_step))
    return out


def _as_block_functions(fn):
    from numba import njit

    from rotorlab.dynamics.jit import CONTRACT, NoAliasCompiler

    return njit(error_model="numpy", fastmath=CONTRACT, pipeline_class=NoAliasCompiler)(fn)


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def variant_costs(n_vehicles: int, repeats: int) -> list[tuple[str, float, float]]:
    """(variant, vehicle-steps/s wall, per CPU-second) of whole flights of N vehicles."""
    from rotorlab.scenario.build import parse_scenario
    from rotorlab.sim.pack import prepare
    from rotorlab.sim.simulate import run_prepared

    base = case_table(1.0, 100)
    variants: list[tuple[str, dict]] = [
        ("baseline: body, RK4, PID at 1 kHz, motor lag, record every 100", base),
        ("Euler integrator (1 derivative a step instead of 4)", {**base, "integrator": "euler"}),
        ("PID at 100 Hz", {**base, "controller": {"type": "quadsim-pid", "rate_hz": 100.0}}),
        ("record every step", {**base, "output": {"every": 1}}),
        ("record every 1000 steps", {**base, "output": {"every": 1000}}),
        ("quaternion model", {**base, "model": "quaternion"}),
        ("no controller (open-loop rotor speeds)", {
            **base, "controller": {"type": "none", "actuation": "speed"},
            "commands": {f"omega{i}_rad_s": 400.0 for i in range(1, 5)},
        }),
        ("drag and a constant wind (quadsim_drag.toml)", {
            **base, "vehicle": str(Path(__file__).resolve().parents[1] / "examples" / "quadsim_drag.toml"),
            "wind": {"kind": "constant", "velocity_m_s": [2.0, 0.0, 0.0]},
        }),
    ]
    out = []
    for name, table in variants:
        sc = parse_scenario(table, "bench", Path("."))
        rows = [prepare(sc)] * n_vehicles
        run_prepared(sc, rows)  # load or compile
        wall, cpu = [], []
        for _ in range(repeats):
            t, c = time.perf_counter(), time.process_time()
            run_prepared(sc, rows)
            wall.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        steps = n_vehicles * sc.n_steps
        out.append((name, steps / min(wall), steps / min(cpu)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000, help="vehicles of the whole-flight variants")
    ap.add_argument("--lanes", type=int, default=32, help="block width of the part timings")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"load average at start: {_loadavg()}; {os.cpu_count()} CPUs")
    parts = part_costs(args.lanes, args.repeats)
    print(f"\nparts (block of {args.lanes} lanes, best of {args.repeats}):")
    print(f"{'part':62s} {'ns/lane/call':>12s} {'calls/step':>10s} {'ns/step':>8s}")
    total = 0.0
    for name, ns, per in parts:
        if name.startswith(("trig", "one derivative")):
            print(f"{name:62s} {ns:12.2f} {per:10.0f} {ns * per:8.1f}  (inside the plant step)")
            continue
        total += ns * per
        print(f"{name:62s} {ns:12.2f} {per:10.0f} {ns * per:8.1f}")
    print(f"{'sum of the parts':62s} {'':12s} {'':10s} {total:8.1f}  ns per vehicle-step on one core")
    rows = variant_costs(args.n, args.repeats)
    base_cpu = rows[0][2]
    print(f"\nwhole flights, N = {args.n}, 1 s at 1 kHz (best of {args.repeats}):")
    print(f"{'variant':62s} {'wall /s':>12s} {'per CPU-s':>12s} {'ns/step/core':>12s} {'vs base':>8s}")
    for name, wall, cpu in rows:
        print(f"{name:62s} {wall:12.3g} {cpu:12.3g} {1e9 / cpu:12.1f} {cpu / base_cpu:8.2f}")
    print(f"\nload average at end: {_loadavg()}")


if __name__ == "__main__":
    main()
