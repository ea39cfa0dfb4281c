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

The yardstick, always run unless ``--peers`` leaves it out: ``plain-numba``, a plain
hand-written numba loop of the same flight (benchmarks/plain_numba.py: prange over the
vehicles, RK4, np.sin/np.cos, the PID written out), checked against rotorlab's final state
before it is timed.

Peers, where importable (``pip install -e '.[bench]'``): RotorPy (its ``Multirotor`` in a
Python loop, and, where torch, torchdiffeq and roma are installed (``rotorpy[batched]``),
its ``BatchedMultirotor``) and crazyflow. Neither takes rotorlab's controller, so each
flies the same references through its own attitude loop and motor model with a PD
altitude loop written here; the output says what each peer flies. A peer skips an N whose
one call would take longer than ``--peer-max-s``: RotorPy's loop by extrapolating its
last rate (its cost is linear in N), the batched peers by timing a short probe at that N.

Run: .venv/bin/python benchmarks/bench_batch.py [--max-n 100000] [--duration 1]
[--repeats 3] [--threads 0] [--peers auto|none|plain-numba,rotorpy,rotorpy-batched,crazyflow]
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import platform
import sys
import time
from typing import Any

from batch_common import (
    DT_S,
    N_VALUES,
    PEERS,
    Flight,
    Row,
    Simulator,
    _reset_peak_rss,
    case_table,
    measure,
    print_header,
    print_ratios,
    print_row,
)
from batch_peers import PEER_BUILDERS, _missing, _version

# ----------------------------------------------------------------- rotorlab


def rotorlab_simulator(duration_s: float, every: int) -> tuple[Simulator, dict[str, Any]]:
    from rotorlab.scenario.build import parse_scenario
    from rotorlab.sim.pack import prepare
    from rotorlab.sim.simulate import run_prepared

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
    versions = {
        "plain-numba": "numba",
        "rotorpy": "rotorpy",
        "rotorpy-batched": "torch",
        "crazyflow": "crazyflow",
    }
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
    if any(sim.name == "plain-numba" for sim in sims):
        threads.append(f"numba prange (plain-numba) {numba.get_num_threads()}")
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
