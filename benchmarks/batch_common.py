"""The hover-and-step case, the measurement of one simulator at one N, and the tables.

Shared by benchmarks/bench_batch.py (the run) and benchmarks/batch_peers.py (the peer
simulators); see bench_batch.py for what is measured and how.
"""

from __future__ import annotations

import gc
import math
import os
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
PEERS = ("plain-numba", "rotorpy", "rotorpy-batched", "crazyflow")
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
