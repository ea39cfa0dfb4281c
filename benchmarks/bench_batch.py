"""Closed-loop vehicle-steps per second and peak memory of a batch of N vehicles.

The "hover-and-step" case: quadsim-plus, body-frame model, RK4 at 1 kHz, motors with
their lag, Quad-Sim PID at 1 kHz; start at hover at z = 1 m, a 10 deg roll step and a
0.5 m altitude step at 0.2 s, ``--duration`` s (default 1). rotorlab flies it through its
own path: ``parse_scenario`` once, ``prepare`` once, then ``run_prepared(scenario,
[prepared] * N)`` (identical rows) with ``output.every`` large so that the recorded rows
stay small. Each N is timed after a warm-up call (the kernel's compilation is cached on
disk, so the warm-up is a load or, in a fresh cache, a compile).

Memory, per N: the peak RSS while that N ran (Linux: the high-water mark, reset through
/proc/self/clear_refs at the start of each N; elsewhere getrusage's ru_maxrss, which only
grows over the process), its rise over the RSS at the start of that N, and for rotorlab
the tracemalloc peak of its calls (numpy registers its buffers with tracemalloc, so this
counts every array the call allocates; tracing costs rotorlab nothing measurable since
the call makes a few dozen allocations). Peers are not traced: tracemalloc would slow
RotorPy's pure-Python loop and cannot see XLA's or torch's buffers.

Speed: vehicle-steps/s = N * steps / the best timed call (wall clock), and per CPU-second
of the process (all threads; 'CPU/wall' is how many cores the call kept busy), so that runs
on a loaded machine can still be compared; the header and the end print the load average.

Peers, where importable (``pip install -e '.[bench]'``): RotorPy (its ``Multirotor`` in a
Python loop, and, where torch, torchdiffeq and roma are installed (``rotorpy[batched]``),
its ``BatchedMultirotor``) and crazyflow. Neither takes rotorlab's controller, so each
flies the same references through its own attitude loop and motor model with a PD
altitude loop written here; the output says what each peer flies. A peer skips an N whose
one call would take longer than ``--peer-max-s``: RotorPy's loop by extrapolating its
last rate (its cost is linear in N), the batched peers by timing a short probe at that N.

Run: .venv/bin/python benchmarks/bench_batch.py [--max-n 100000] [--duration 1]
[--repeats 3] [--threads 0] [--peers auto|none|rotorpy,rotorpy-batched,crazyflow]
"""

from __future__ import annotations

import argparse
import gc
import importlib.util
import math
import os
import platform
import resource
import sys
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

N_VALUES = (1, 100, 1000, 10000, 100000)
DT_S = 0.001
STEP_TIME_S = 0.2
ROLL_STEP_DEG = 10.0
Z0_M = 1.0
Z_STEP_M = 0.5
PEERS = ("rotorpy", "rotorpy-batched", "crazyflow")
# altitude PD of the peers (acceleration per m and per m/s), thrust = m (g + a) / cos(roll_ref)
PEER_KP_Z = 4.0
PEER_KD_Z = 3.0
MIB = 1024.0 * 1024.0


def case_table(duration_s: float, every: int) -> dict[str, Any]:
    """The hover-and-step case as a scenario file's table."""
    return {
        "name": "hover_and_step",
        "description": "hover at z = 1 m; 10 deg roll step and 0.5 m altitude step at 0.2 s",
        "vehicle": "quadsim-plus",
        "model": "body",
        "integrator": "rk4",
        "dt_s": DT_S,
        "duration_s": duration_s,
        "initial": {"z_m": Z0_M, "rotor_speed": "hover"},
        "controller": {"type": "quadsim-pid"},
        "commands": {
            "phi_deg": {"kind": "step", "time_s": STEP_TIME_S, "final": ROLL_STEP_DEG},
            "z_m": {"kind": "step", "time_s": STEP_TIME_S, "initial": Z0_M, "final": Z0_M + Z_STEP_M},
        },
        "output": {"every": every},
    }


# ----------------------------------------------------------------- memory


def _reset_peak_rss() -> bool:
    """Reset the process's RSS high-water mark (Linux); False where it cannot be reset."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _peak_rss() -> int:
    """Peak RSS in bytes (getrusage: KiB on Linux, bytes on macOS)."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak) if sys.platform == "darwin" else int(peak) * 1024


def _current_rss() -> int | None:
    """Current RSS in bytes, where /proc tells it."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


# ----------------------------------------------------------------- measuring


@dataclass
class Flight:
    """One simulator at one N. ``run(steps)`` flies the case from its initial state for
    ``steps`` steps (timed with the full count); ``reset`` (untimed) comes before each run;
    ``warm`` (untimed, counted in the setup) compiles where the simulator compiles per N;
    ``summary(result)`` gives (z [m], roll [deg]) of vehicle 0 at the end and how many
    vehicles finished with a finite state."""

    run: Callable[[int], Any]
    summary: Callable[[Any], tuple[float, float, int]]
    reset: Callable[[], None] = lambda: None
    warm: Callable[[], None] = lambda: None
    probe: Callable[[int], float] | None = None  # seconds for a few steps, where it differs from run


@dataclass
class Row:
    n: int
    steps: int = 0
    best_s: float = math.nan
    calls: int = 0
    setup_s: float = math.nan
    peak_rss: int | None = None
    rss_rise: int | None = None
    traced: int | None = None
    z_end: float = math.nan
    roll_end: float = math.nan
    finished: int = 0
    skipped: str = ""
    cpu_s: float = math.nan  # process CPU time of the best call, all threads

    @property
    def rate(self) -> float:
        return self.n * self.steps / self.best_s if self.calls else math.nan

    @property
    def rate_per_cpu(self) -> float:
        return self.n * self.steps / self.cpu_s if self.calls and self.cpu_s > 0 else math.nan


@dataclass
class Simulator:
    name: str
    what: str
    build: Callable[[int], Flight]
    rows: list[Row] = field(default_factory=list)
    capped: bool = True  # peers skip an N that would take too long; rotorlab does not
    linear: bool = False  # time grows as N (one object per vehicle): extrapolate, do not probe


def _probe_seconds(flight: Flight, n_steps: int) -> float:
    """Estimated seconds of one full call, from a short run of the same flight."""
    k = max(5, min(n_steps, n_steps // 50))
    if flight.probe is not None:
        return flight.probe(k) * n_steps / k
    flight.reset()
    flight.run(min(2, k))  # first-call costs out of the way
    flight.reset()
    t0 = time.perf_counter()
    flight.run(k)
    return (time.perf_counter() - t0) * n_steps / k


def measure(
    sim: Simulator,
    n: int,
    n_steps: int,
    repeats: int,
    repeat_budget_s: float,
    max_call_s: float | None,
    trace: bool,
) -> Row:
    """Build, warm, then time ``repeats`` calls (fewer once ``repeat_budget_s`` is spent).

    With ``max_call_s``, a short probe first estimates one call; over it, the row is skipped.
    """
    row = Row(n=n, steps=n_steps)
    gc.collect()
    resettable = _reset_peak_rss()
    start_rss = _current_rss()
    t0 = time.perf_counter()
    flight = sim.build(n)
    if max_call_s is not None and not sim.linear:
        estimate = _probe_seconds(flight, n_steps)
        if estimate > max_call_s:
            row.skipped = (
                f"one call would take ~{estimate:,.0f} s (short probe; > --peer-max-s {max_call_s:g})"
            )
            return row
    flight.warm()
    if sim.capped:
        row.setup_s = time.perf_counter() - t0
    best = math.inf
    spent = 0.0
    result = None
    traced_peak = 0
    for _ in range(max(1, repeats)):
        flight.reset()
        if trace:
            tracemalloc.start()
            base = tracemalloc.get_traced_memory()[0]
        c1, t1 = time.process_time(), time.perf_counter()
        result = flight.run(n_steps)
        elapsed, cpu = time.perf_counter() - t1, time.process_time() - c1
        if trace:
            traced_peak = max(traced_peak, tracemalloc.get_traced_memory()[1] - base)
            tracemalloc.stop()
        if elapsed < best:
            best, row.cpu_s = elapsed, cpu
        spent += elapsed
        row.calls += 1
        if spent >= repeat_budget_s:
            break
    row.best_s = best
    row.z_end, row.roll_end, row.finished = flight.summary(result)
    row.peak_rss = _peak_rss()
    if resettable and start_rss is not None:
        row.rss_rise = max(0, row.peak_rss - start_rss)
    row.traced = traced_peak if trace else None
    del result, flight
    gc.collect()
    return row


# ----------------------------------------------------------------- rotorlab


def rotorlab_simulator(duration_s: float, every: int) -> tuple[Simulator, dict[str, Any]]:
    from rotorlab.scenario import parse_scenario
    from rotorlab.simulate import prepare, run_prepared

    scenario = parse_scenario(case_table(duration_s, every), "bench.toml")
    t0 = time.perf_counter()
    prepared = prepare(scenario)
    prepare_first_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    prepared = prepare(scenario)
    prepare_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    warm = run_prepared(scenario, [prepared])  # loads (or compiles) the cached kernel
    warm_s = time.perf_counter() - t0
    out_bytes = sum(a.nbytes for a in warm if a.ndim == 3)
    info = {
        "scenario": scenario,
        "warm_s": warm_s,
        "prepare_s": (prepare_first_s, prepare_s),
        "out_bytes_per_vehicle": out_bytes,
        "in_bytes_per_vehicle": prepared.x0.nbytes + prepared.params.nbytes,
        "rows": warm.state.shape[1],
    }

    def build(n: int) -> Flight:
        rows = [prepared] * n

        def summary(out: dict[str, Any]) -> tuple[float, float, int]:
            last = int(out.n_rec[0]) - 1
            z, phi = float(out.state[0, last, 2]), float(out.state[0, last, 3])
            return z, math.degrees(phi), int((out.status == 0).sum())

        return Flight(run=lambda _steps: run_prepared(scenario, rows), summary=summary)

    what = (
        "quadsim-plus, body model, RK4 at 1 kHz, motor lag, Quad-Sim PID at 1 kHz "
        f"(run_prepared, output.every = {every}, float64)"
    )
    return Simulator("rotorlab", what, build, capped=False), info


# ----------------------------------------------------------------- peers


def _peer_refs(t: float) -> tuple[float, float]:
    """(z_ref [m], roll_ref [rad]) of the case at time t."""
    on = t >= STEP_TIME_S - 1e-12
    return (Z0_M + Z_STEP_M if on else Z0_M), (math.radians(ROLL_STEP_DEG) if on else 0.0)


def _quadsim_rotorpy_params() -> dict[str, Any]:
    """quadsim-plus as a RotorPy parameter dict (no aerodynamics)."""
    import numpy as np

    from rotorlab.vehicle import load_vehicle

    v = load_vehicle("quadsim-plus")
    inertia = v.inertia_kg_m2
    return {
        "mass": v.mass_kg,
        "Ixx": inertia[0, 0], "Iyy": inertia[1, 1], "Izz": inertia[2, 2],
        "Ixy": inertia[0, 1], "Ixz": inertia[0, 2], "Iyz": inertia[1, 2],
        "num_rotors": 4,
        "rotor_pos": {f"r{i + 1}": np.array(v.rotor_positions_b[i], dtype=float) for i in range(4)},
        # RotorPy's rotor_directions multiply the reaction torque: -1 for a CCW rotor
        "rotor_directions": -np.asarray(v.rotor_spin, dtype=float),
        "rI": np.zeros(3),
        "c_Dx": 0.0, "c_Dy": 0.0, "c_Dz": 0.0,
        "k_eta": v.thrust_coeff, "k_m": v.torque_coeff,
        "k_d": 0.0, "k_z": 0.0, "k_h": 0.0, "k_flap": 0.0,
        "tau_m": v.motor_time_constant_s,
        "rotor_speed_min": v.min_speed_rad_s, "rotor_speed_max": v.max_speed_rad_s,
        "motor_noise_std": 0.0,
        "hover_speed": v.hover_speed_rad_s, "gravity": v.gravity_m_s2,
    }  # fmt: skip


def rotorpy_simulator(n_steps: int) -> Simulator:
    """RotorPy's Multirotor, one Python object per vehicle, stepped in a Python loop."""
    import numpy as np
    from rotorpy.vehicles.multirotor import Multirotor
    from scipy.spatial.transform import Rotation

    params = _quadsim_rotorpy_params()
    mass, g, hover = params["mass"], params["gravity"], params["hover_speed"]
    q_level = np.array([0.0, 0.0, 0.0, 1.0])
    q_roll = Rotation.from_euler("x", ROLL_STEP_DEG, degrees=True).as_quat()

    def initial() -> dict[str, np.ndarray]:
        return {
            "x": np.array([0.0, 0.0, Z0_M]), "v": np.zeros(3), "q": q_level.copy(),
            "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, hover),
        }  # fmt: skip

    def build(n: int) -> Flight:
        quads = [
            Multirotor(
                params, initial_state=initial(), control_abstraction="cmd_ctatt", aero=False,
                integrator_kwargs={"method": "RK45", "first_step": DT_S},
            )
            for _ in range(n)
        ]  # fmt: skip

        def run(steps: int) -> list[dict[str, np.ndarray]]:
            states = [initial() for _ in range(n)]
            for k in range(steps):
                z_ref, roll = _peer_refs(k * DT_S)
                q_cmd = q_roll if roll else q_level
                for i, quad in enumerate(quads):
                    s = states[i]
                    thrust = mass * (g + PEER_KP_Z * (z_ref - s["x"][2]) - PEER_KD_Z * s["v"][2])
                    states[i] = quad.step(s, {"cmd_thrust": thrust / math.cos(roll), "cmd_q": q_cmd}, DT_S)
            return states

        def summary(states: list[dict[str, np.ndarray]]) -> tuple[float, float, int]:
            s = states[0]
            roll = Rotation.from_quat(s["q"]).as_euler("xyz", degrees=True)[0]
            ok = sum(bool(np.all(np.isfinite(st["x"]))) for st in states)
            return float(s["x"][2]), float(roll), ok

        return Flight(run=run, summary=summary)

    what = (
        "rotorpy.vehicles.Multirotor with quadsim-plus's numbers (no aero), motor lag, "
        "RotorPy's own cmd_ctatt attitude loop + PD altitude loop here, scipy solve_ivp RK45 "
        "(first_step = 1 ms) per 1 ms step, one Python object per vehicle, float64"
    )
    return Simulator("rotorpy", what, build, linear=True)


def rotorpy_batched_simulator(n_steps: int) -> Simulator:
    """RotorPy's BatchedMultirotor (torch), all N vehicles in one tensor."""
    import torch
    from rotorpy.vehicles.multirotor import BatchedMultirotor, BatchedMultirotorParams
    from scipy.spatial.transform import Rotation

    params = _quadsim_rotorpy_params()
    mass, g, hover = params["mass"], params["gravity"], params["hover_speed"]
    dev = torch.device("cpu")
    q_roll_np = Rotation.from_euler("x", ROLL_STEP_DEG, degrees=True).as_quat()

    def build(n: int) -> Flight:
        bparams = BatchedMultirotorParams([params] * n, n, dev)

        def initial() -> dict[str, torch.Tensor]:
            x = torch.zeros(n, 3, dtype=torch.double)
            x[:, 2] = Z0_M
            q = torch.zeros(n, 4, dtype=torch.double)
            q[:, 3] = 1.0
            return {
                "x": x, "v": torch.zeros(n, 3, dtype=torch.double), "q": q,
                "w": torch.zeros(n, 3, dtype=torch.double), "wind": torch.zeros(n, 3, dtype=torch.double),
                "rotor_speeds": torch.full((n, 4), hover, dtype=torch.double),
            }  # fmt: skip

        quad = BatchedMultirotor(
            bparams, n, initial(), dev, control_abstraction="cmd_ctatt", aero=False, integrator="rk4"
        )
        idxs = torch.arange(n)
        q_level = torch.tensor([0.0, 0.0, 0.0, 1.0], dtype=torch.double).repeat(n, 1)
        q_roll = torch.tensor(q_roll_np, dtype=torch.double).repeat(n, 1)

        def run(steps: int) -> dict[str, torch.Tensor]:
            s = initial()
            with torch.no_grad():
                for k in range(steps):
                    z_ref, roll = _peer_refs(k * DT_S)
                    acc = g + PEER_KP_Z * (z_ref - s["x"][:, 2]) - PEER_KD_Z * s["v"][:, 2]
                    thrust = (mass / math.cos(roll)) * acc
                    control = {"cmd_thrust": thrust.unsqueeze(-1), "cmd_q": q_roll if roll else q_level}
                    s = quad.step(s, control, DT_S, idxs)
            return s

        def summary(s: dict[str, torch.Tensor]) -> tuple[float, float, int]:
            roll = Rotation.from_quat(s["q"][0].numpy()).as_euler("xyz", degrees=True)[0]
            ok = int(torch.isfinite(s["x"]).all(dim=1).sum())
            return float(s["x"][0, 2]), float(roll), ok

        return Flight(run=run, summary=summary)

    what = (
        "rotorpy.vehicles.BatchedMultirotor (torch, CPU) with quadsim-plus's numbers (no aero), "
        "motor lag, RotorPy's own cmd_ctatt attitude loop + PD altitude loop here, torchdiffeq "
        "RK4 at 1 kHz, float64"
    )
    return Simulator("rotorpy-batched", what, build)


def crazyflow_simulator(n_steps: int) -> Simulator:
    """crazyflow's Sim (JAX, CPU), N worlds of one drone, the whole flight in one jit call."""
    import warnings

    import jax
    import jax.numpy as jnp
    import mujoco
    import numpy as np
    from crazyflow import Control, Drone, Dynamics, Sim
    from crazyflow.dynamics import load_params
    from crazyflow.sim.integration import Integrator
    from crazyflow.sim.pipeline import insert_fn_before
    from scipy.spatial.transform import Rotation

    freq = int(round(1.0 / DT_S))
    g = 9.81
    roll_rad = math.radians(ROLL_STEP_DEG)
    drone = Drone.cf21B_500

    def build(n: int) -> Flight:
        # MuJoCo warns that the drone spec is attached with an empty prefix and would log that
        # to MUJOCO_LOG.TXT in the working directory: silenced while the scene is built
        previous = mujoco.get_mju_user_warning()
        try:
            mujoco.set_mju_user_warning(lambda _msg: None)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                sim = Sim(
                    n_worlds=n, n_drones=1, drone=drone, dynamics=Dynamics.first_principles,
                    control=Control.attitude, integrator=Integrator.rk4, freq=freq, attitude_freq=freq,
                    force_torque_freq=freq, device="cpu",
                )  # fmt: skip
        finally:
            mujoco.set_mju_user_warning(previous)
        p = load_params(Dynamics.first_principles, sim.drone)
        mass = float(p["mass"])
        c0, c1, c2 = (float(c) for c in p["rpm2thrust"])  # thrust per rotor [N] = c0 + c1 rpm + c2 rpm^2
        per_rotor = mass * g / 4.0
        hover_rpm = (-c1 + math.sqrt(c1 * c1 - 4.0 * c2 * (c0 - per_rotor))) / (2.0 * c2)

        def hover_and_step(data):
            """Attitude setpoint [roll, pitch, yaw, thrust N] of the case, before their controller."""
            t = data.core.steps[..., 0] / data.core.freq
            on = (t >= STEP_TIME_S - 1e-9)[:, None]
            z, vz = data.states.pos[..., 2], data.states.vel[..., 2]
            z_ref = jnp.where(on, Z0_M + Z_STEP_M, Z0_M)
            roll = jnp.where(on, roll_rad, 0.0)
            thrust = mass * (g + PEER_KP_Z * (z_ref - z) - PEER_KD_Z * vz) / jnp.cos(roll)
            zero = jnp.zeros_like(z)
            att = data.controls.attitude
            cmd = jnp.stack([roll, zero, zero, thrust], axis=-1).astype(att.staged_cmd.dtype)
            return data.replace(controls=data.controls.replace(attitude=att.replace(staged_cmd=cmd)))

        insert_fn_before(sim.step_pipeline, "attitude_controller", hover_and_step, name="hover_and_step")
        sim.build_step_fn()
        st = sim.default_data.states
        st = st.replace(pos=st.pos.at[..., 2].set(Z0_M), rotor_vel=jnp.full_like(st.rotor_vel, hover_rpm))
        sim.default_data = sim.default_data.replace(states=st)

        def reset() -> None:
            sim.reset()
            jax.block_until_ready(sim.data)

        def run(steps: int):
            sim.step(steps)  # jitted with a static step count: the first call per count compiles
            jax.block_until_ready(sim.data)
            return sim.data.states

        def probe(k: int) -> float:
            reset()
            run(k)
            reset()
            t1 = time.perf_counter()
            run(k)
            return time.perf_counter() - t1

        def warm() -> None:
            reset()
            run(n_steps)

        def summary(states) -> tuple[float, float, int]:
            pos = np.asarray(states.pos)
            roll = Rotation.from_quat(np.asarray(states.quat[0, 0], dtype=float)).as_euler("xyz")[0]
            ok = int(np.isfinite(pos).all(axis=(1, 2)).sum())
            return float(pos[0, 0, 2]), math.degrees(roll), ok

        return Flight(run=run, summary=summary, reset=reset, warm=warm, probe=probe)

    x64 = "float64" if jax.config.jax_enable_x64 else "float32"
    what = (
        f"crazyflow Sim, its own drone ({drone}) and model (first_principles, rotor dynamics), "
        "its Mellinger attitude loop at 1 kHz + PD altitude loop here as a pipeline stage, "
        f"RK4 at 1 kHz, whole flight in one jitted scan, JAX on CPU, {x64}"
    )
    return Simulator("crazyflow", what, build)


PEER_BUILDERS = {
    "rotorpy": (("rotorpy",), rotorpy_simulator),
    "rotorpy-batched": (("rotorpy", "torch", "torchdiffeq", "roma"), rotorpy_batched_simulator),
    "crazyflow": (("crazyflow", "jax"), crazyflow_simulator),
}


def _missing(modules: tuple[str, ...]) -> list[str]:
    return [m for m in modules if importlib.util.find_spec(m) is None]


def _version(module: str) -> str:
    try:
        from importlib.metadata import version

        return version(module)
    except Exception:  # noqa: BLE001 - a version is only printed
        return "?"


# ----------------------------------------------------------------- printing


def _fmt(value: float | int | None, spec: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return format(value, spec)


def print_header(sim: Simulator) -> None:
    print(f"\n{sim.name}: {sim.what}")
    head = (
        f"{'N':>7} {'vehicle-steps/s':>15} {'per CPU-s':>11} {'CPU/wall':>8} {'best call s':>11} "
        f"{'calls':>5} {'setup s':>8} {'peak RSS MiB':>12} {'+RSS MiB':>9} {'traced MiB':>10} "
        f"{'z end m':>8} {'roll end':>8} {'ok':>7}"
    )
    if sim.name != "rotorlab":
        head += f" {'rotorlab/this':>13}"
    print(head)
    print("-" * len(head), flush=True)


def print_row(sim: Simulator, r: Row, rotorlab_rows: dict[int, Row]) -> None:
    if r.skipped:
        print(f"{r.n:>7} skipped: {r.skipped}", flush=True)
        return
    line = (
        f"{r.n:>7} {_fmt(r.rate, ',.0f'):>15} {_fmt(r.rate_per_cpu, ',.0f'):>11} "
        f"{_fmt(r.cpu_s / r.best_s, '.2f'):>8} {_fmt(r.best_s, '.4f'):>11} {r.calls:>5} "
        f"{_fmt(r.setup_s, '.2f'):>8} "
        f"{_fmt(None if r.peak_rss is None else r.peak_rss / MIB, ',.1f'):>12} "
        f"{_fmt(None if r.rss_rise is None else r.rss_rise / MIB, ',.1f'):>9} "
        f"{_fmt(None if r.traced is None else r.traced / MIB, ',.2f'):>10} "
        f"{r.z_end:>8.3f} {r.roll_end:>8.2f} {r.finished:>7}"
    )
    if sim.name != "rotorlab":
        base = rotorlab_rows.get(r.n)
        line += f" {_fmt(base.rate / r.rate if base else None, ',.2f'):>13}"
    print(line, flush=True)


def print_ratios(sims: list[Simulator], ns: list[int]) -> None:
    rl = {r.n: r for r in sims[0].rows if not r.skipped}
    peers = sims[1:]
    if not peers:
        return
    print(
        "\nvehicle-steps/s, and rotorlab / peer at the same N in this process "
        "(ratio: of wall-clock rates; per CPU: of rates per CPU-second):"
    )
    head = f"{'N':>7} {'rotorlab':>12}" + "".join(f" {p.name:>16} {'ratio':>7} {'per CPU':>7}" for p in peers)
    print(head)
    print("-" * len(head))
    for n in ns:
        base = rl.get(n)
        line = f"{n:>7} {_fmt(base.rate if base else None, ',.0f'):>12}"
        for p in peers:
            row = next((r for r in p.rows if r.n == n), None)
            if row is None or row.skipped:
                line += f" {'skipped':>16} {'-':>7} {'-':>7}"
                continue
            ratio = base.rate / row.rate if base else None
            per_cpu = base.rate_per_cpu / row.rate_per_cpu if base else None
            line += f" {_fmt(row.rate, ',.0f'):>16} {_fmt(ratio, ',.2f'):>7} {_fmt(per_cpu, ',.2f'):>7}"
        print(line)


# ----------------------------------------------------------------- main


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-n", type=int, default=100000, help="largest N of 1, 100, ..., 100000 (100000)")
    ap.add_argument("--duration", type=float, default=1.0, help="flight duration in s (1.0)")
    ap.add_argument("--repeats", type=int, default=3, help="timed calls per N, best reported (3)")
    ap.add_argument(
        "--repeat-budget-s", type=float, default=60.0,
        help="stop repeating at an N once its timed calls took this long (60)",
    )  # fmt: skip
    ap.add_argument("--every", type=int, default=100, help="rotorlab output.every, steps per row (100)")
    ap.add_argument(
        "--threads",
        type=int,
        default=0,
        help="threads of numba (rotorlab) and torch (rotorpy-batched); 0: each library's default (0)",
    )
    ap.add_argument(
        "--peers", default="auto",
        help="'auto' (every importable peer), 'none', or a comma list of " + ", ".join(PEERS),
    )  # fmt: skip
    ap.add_argument(
        "--peer-max-s", type=float, default=60.0,
        help="a peer skips an N whose call would take longer than this at its last rate (60)",
    )  # fmt: skip
    args = ap.parse_args(argv)
    if args.duration <= 0 or args.repeats < 1 or args.every < 1 or args.max_n < 1 or args.threads < 0:
        ap.error("--duration, --repeats, --every and --max-n must be positive, --threads >= 0")
    return args


def main(argv: list[str] | None = None) -> None:
    args = parse_args(argv)
    ns = [n for n in N_VALUES if n <= args.max_n]
    if args.peers == "none":
        wanted: list[str] = []
    elif args.peers == "auto":
        wanted = list(PEERS)
    else:
        wanted = [p.strip() for p in args.peers.split(",") if p.strip()]
        unknown = [p for p in wanted if p not in PEERS]
        if unknown:
            raise SystemExit(f"--peers: unknown {', '.join(unknown)}; known: {', '.join(PEERS)}")
    available, notes = [], []
    for name in wanted:
        missing = _missing(PEER_BUILDERS[name][0])
        if missing:
            notes.append(f"{name}: not run, {', '.join(missing)} not importable")
        else:
            available.append(name)
    if "crazyflow" in available:
        # crazyflow needs SCIPY_ARRAY_API=1 before scipy is first imported (rotorlab imports it)
        import crazyflow  # noqa: F401

    import numba
    import numpy as np

    if args.threads:
        numba.set_num_threads(min(args.threads, numba.config.NUMBA_NUM_THREADS))

    rotorlab_sim, info = rotorlab_simulator(args.duration, args.every)
    scenario = info["scenario"]
    n_steps = scenario.n_steps
    sims = [rotorlab_sim]
    for name in available:
        try:
            sims.append(PEER_BUILDERS[name][1](n_steps))
        except Exception as exc:  # noqa: BLE001 - a broken peer install is reported, not fatal
            notes.append(f"{name}: not run, {type(exc).__name__}: {exc}")

    load = os.getloadavg()
    print(
        "hover-and-step: start at hover at z = 1 m, 10 deg roll step and 0.5 m altitude step "
        f"at 0.2 s, {args.duration:g} s = {n_steps} steps of {DT_S * 1e3:g} ms"
    )
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
        f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at start; python "
        f"{platform.python_version()}, numpy {np.__version__}, numba {numba.__version__}"
    )
    versions = {"rotorpy": "rotorpy", "rotorpy-batched": "torch", "crazyflow": "crazyflow"}
    if len(sims) > 1:
        print("peers: " + ", ".join(f"{s.name} ({versions[s.name]} {_version(versions[s.name])})"
                                    for s in sims[1:]))  # fmt: skip
    for note in notes:
        print(f"  {note}")
    threads = [f"numba (rotorlab) {numba.get_num_threads()}"]
    if any(sim.name == "rotorpy-batched" for sim in sims):
        import torch

        if args.threads:
            torch.set_num_threads(args.threads)
        threads.append(f"torch (rotorpy-batched) {torch.get_num_threads()}")
    if any(sim.name == "crazyflow" for sim in sims):
        threads.append("JAX/XLA (crazyflow) its own default")
    print("threads: " + ", ".join(threads) + ("" if args.threads else " (library defaults)"))
    print(
        f"rotorlab: prepare() once, {info['prepare_s'][0]:.2f} s the first time in this process "
        f"({info['prepare_s'][1] * 1e3:.2f} ms the second); warm-up call (N = 1, cached kernel "
        f"load or compile) {info['warm_s']:.2f} s; "
        f"per vehicle: inputs (x0, params) {info['in_bytes_per_vehicle']} B, recorded outputs "
        f"{info['out_bytes_per_vehicle']} B ({info['rows']} rows, every {args.every} steps)"
    )
    rss_note = (
        "peak RSS: high-water mark of this process while that N ran (reset per N via "
        "/proc/self/clear_refs); +RSS: its rise over the RSS when that N started"
        if _reset_peak_rss()
        else "peak RSS: getrusage ru_maxrss, the process's peak so far (cannot be reset here)"
    )
    print(rss_note + "; traced: tracemalloc peak of rotorlab's calls (numpy buffers included)")
    print(
        "vehicle-steps/s = N * steps / best call; 'setup s' (untimed): a peer's build, probe and "
        "warm-up at that N (crazyflow compiles per N); z end, roll end: vehicle 0 at the end; "
        "ok: vehicles that finished with a finite state"
    )
    sys.stdout.flush()

    rotorlab_rows: dict[int, Row] = {}
    for sim in sims:
        print_header(sim)
        last_rate = math.nan
        stop = ""  # once an N is skipped or fails, larger N are not tried
        for n in ns:
            row = Row(n=n, skipped=stop)
            if not stop and sim.capped and sim.linear and not math.isnan(last_rate):
                estimate = n * n_steps / last_rate
                if estimate > args.peer_max_s:
                    row.skipped = (
                        f"one call would take ~{estimate:,.0f} s at the rate of N = {sim.rows[-1].n} "
                        f"(> --peer-max-s {args.peer_max_s:g})"
                    )
            if not row.skipped:
                try:
                    row = measure(
                        sim, n, n_steps, args.repeats, args.repeat_budget_s,
                        args.peer_max_s if sim.capped else None, trace=sim.name == "rotorlab",
                    )  # fmt: skip
                except Exception as exc:  # noqa: BLE001 - a peer that fails at some N is reported
                    if sim.name == "rotorlab":
                        raise
                    first_line = str(exc).splitlines()[0][:100] if str(exc) else ""
                    row = Row(n=n, skipped=f"failed: {type(exc).__name__}: {first_line}")
                    gc.collect()
            sim.rows.append(row)
            print_row(sim, row, rotorlab_rows)
            if row.skipped:
                stop = stop or (
                    "larger than a failed N" if "failed" in row.skipped else "larger than a skipped N"
                )
                continue
            last_rate = row.rate
            if sim.name == "rotorlab":
                rotorlab_rows[n] = row
    print_ratios(sims, ns)
    load = os.getloadavg()
    print(f"\nload average at end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
