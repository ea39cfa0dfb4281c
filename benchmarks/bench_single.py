"""Vehicle-steps per second of one vehicle on the Quad-Sim demo (RK4, 1 kHz, motors + PID).

Run: .venv/bin/python benchmarks/bench_single.py  (or `make bench`). Compilation is
cached on disk; the first call in a fresh checkout includes it and is reported apart.
"""

from __future__ import annotations

import time
from pathlib import Path

from rotorlab.scenario.build import load_scenario
from rotorlab.sim.pack import prepare
from rotorlab.sim.simulate import run_prepared, simulate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "quadsim_demo.toml"


def main(repeats: int = 20) -> None:
    scenario = load_scenario(EXAMPLE)
    t0 = time.perf_counter()
    simulate(scenario)
    first = time.perf_counter() - t0
    prepared = [prepare(scenario)]
    best_kernel = best_total = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        run_prepared(scenario, prepared)
        best_kernel = min(best_kernel, time.perf_counter() - t0)
        t0 = time.perf_counter()
        simulate(scenario)
        best_total = min(best_total, time.perf_counter() - t0)
    steps = scenario.n_steps
    print(f"scenario: {EXAMPLE.name}, {steps} steps of {scenario.dt_s * 1e3:g} ms, RK4, motors + PID")
    print(f"first call (load or compile): {first:.2f} s")
    print(f"kernel only:  {steps / best_kernel:,.0f} vehicle-steps/s  ({best_kernel * 1e3:.2f} ms)")
    print(f"simulate():   {steps / best_total:,.0f} vehicle-steps/s  ({best_total * 1e3:.2f} ms)")


if __name__ == "__main__":
    main()
