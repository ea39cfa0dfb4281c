"""The fused RK4 plant step of the hover-and-step flight counted in its machine code, against the
floor its floating-point work puts under it on this CPU, and timed.

Timings on a shared machine vary from hour to hour (3-5x here); the machine code does not.
This compiles the demo shape's plant step (body model, RK4, speed-lag motors: the kernel
module of rotorlab.sim.codegen) into a small wrapper, takes the assembly LLVM wrote for this
CPU, finds its lane loop (the SIMD body a block of vehicles runs, and the scalar body of a
lone vehicle) and counts in each: instructions, floating-point operations (multiplies and
fused multiply-adds apart from adds, subtractions and divisions), register spills (stores to
and loads from the stack) and the operations that read an operand from the stack.

Then it measures the core's clock with a chain of dependent integer additions and xors (one
cycle each on the x86-64 cores in use), and prints the floor: multiplies and fused
multiply-adds run only on a core's FMA pipes, ``--fma-pipes`` of them (two on Zen 3, Skylake
and Ice Lake), so a step can take no fewer cycles than its multiplies and FMAs over that
(adds may run beside them on Zen 3's add pipes; on Intel's cores they share the FMA pipes,
and the true floor is higher). It times the step in a compiled loop, on a block of
``--lanes`` vehicles and on one vehicle whose steps follow one another, in the same run.

Run: .venv/bin/python benchmarks/kernel_anatomy.py [--lanes 32] [--fma-pipes 2]
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from batch_common import case_table  # noqa: E402  (the hover-and-step case)

#: the floating-point arithmetic mnemonics (AVX/AVX-512, scalar and packed doubles), by kind
_MUL = re.compile(r"^v(fn?madd|fn?msub|fmaddsub|fmsubadd)\d*[sp]d$|^vmul[sp]d$")
_ADD = re.compile(r"^v(add|sub|div|sqrt|min|max)[sp]d$")
_INSN = re.compile(r"^\s+([a-z][a-z0-9]*)\s*(.*)$")
_LABEL = re.compile(r"^(\.?LBB\d+_\d+):")
_JUMP = re.compile(r"^\s+j[a-z]+\s+(\.?LBB\d+_\d+)")
_STACK = r"-?\d*\(%rsp\)"


@dataclass(frozen=True)
class LoopCounts:
    """Static counts of one loop body (one pass of it)."""

    instructions: int
    mul_fma: int
    add_other: int
    spill_stores: int
    spill_loads: int
    stack_operands: int
    doubles_per_op: int

    @property
    def fp(self) -> int:
        return self.mul_fma + self.add_other


def loop_bodies(asm: str) -> list[list[str]]:
    """The instructions between each label and a later jump back to it (a loop body, its
    inner loops included)."""
    lines = asm.splitlines()
    where = {m.group(1): i for i, line in enumerate(lines) if (m := _LABEL.match(line))}
    bodies = []
    for i, line in enumerate(lines):
        m = _JUMP.match(line)
        if m and m.group(1) in where and where[m.group(1)] < i:
            bodies.append([x for x in lines[where[m.group(1)] : i + 1] if _INSN.match(x)])
    return bodies


def count(body: list[str]) -> LoopCounts:
    """Counts of one loop body; ``doubles_per_op``: 8 (zmm), 4 (ymm) or 1 (scalar)."""
    ops = Counter(_INSN.match(x).group(1) for x in body)
    mul = sum(n for op, n in ops.items() if _MUL.match(op))
    add = sum(n for op, n in ops.items() if _ADD.match(op))
    stores = sum(1 for x in body if re.match(rf"^\s+vmov\w+\s+%[xyz]mm\d+, {_STACK}", x))
    loads = sum(1 for x in body if re.match(rf"^\s+vmov\w+\s+{_STACK}, %[xyz]mm\d+", x))
    operands = sum(1 for x in body if re.match(rf"^\s+v(fn?m|mul|add|sub|div)\w+\s+{_STACK}", x))
    width = 8 if "%zmm" in " ".join(body) else 4 if "%ymm" in " ".join(body) else 1
    return LoopCounts(len(body), mul, add, stores, loads, operands, width)


def plant_step_kernel():
    """The kernel module of the hover-and-step shape and the prepared case."""
    from rotorlab.scenario.build import parse_scenario
    from rotorlab.sim.codegen import kernel_module
    from rotorlab.sim.pack import prepare

    sc = parse_scenario(case_table(1.0, 1000), "bench", Path("."))
    return kernel_module(*sc.kernel_shape), prepare(sc), sc


def plant_step_loops(kernel) -> tuple[LoopCounts, LoopCounts]:
    """(SIMD body, scalar body) of the plant step's lane loop: the two loops with the most
    floating-point work, told apart by their vector width."""
    from numba import njit

    from rotorlab.layout import ND, NP, NX

    step = kernel.plant_step

    @njit
    def one(X, XN, OMEGA, P, D, h, WIDE):
        step(X, XN, OMEGA, P, D, h, WIDE)

    a = np.zeros((NX, 4))
    one(a, a.copy(), np.zeros((4, 4)), np.zeros((NP, 4)), np.zeros((ND, 4)), 1e-3, np.zeros(4, np.int64))
    asm = next(iter(one.inspect_asm().values()))
    counted = sorted((count(b) for b in loop_bodies(asm)), key=lambda c: c.fp, reverse=True)
    simd = next(c for c in counted if c.doubles_per_op > 1)
    scalar = next(c for c in counted if c.doubles_per_op == 1)
    return simd, scalar


def clock_hz(repeats: int = 5) -> float:
    """The core's clock from a chain of dependent integer additions and xors (one cycle each)."""
    from numba import njit

    @njit
    def chain(n, a, b):
        x = a
        for _ in range(n):
            x = (x + b) ^ a  # two dependent one-cycle operations
        return x

    n = 50_000_000
    chain(10, 3, 5)
    best = min(_timed(lambda: chain(n, 3, 5)) for _ in range(repeats))
    return 2 * n / best


def _timed(f) -> float:
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def step_times(kernel, prep, lanes: int, repeats: int) -> tuple[float, float]:
    """(ns per vehicle-step on a block of ``lanes`` vehicles, ns per step of one vehicle whose
    steps follow one another) of the plant step in a compiled loop."""
    from numba import njit

    from rotorlab.layout import ND, NX, S_ATT

    step = kernel.plant_step

    @njit
    def steps(X, XN, OMEGA, P, D, h, WIDE, n):
        for _ in range(n):
            step(X, XN, OMEGA, P, D, h, WIDE)
            step(XN, X, OMEGA, P, D, h, WIDE)

    out = []
    for L in (lanes, 1):
        X = np.ascontiguousarray(np.repeat(prep.x0[:, None], L, 1))
        X[S_ATT] += 0.1
        XN = np.empty_like(X)
        P = np.ascontiguousarray(np.repeat(prep.params[:, None], L, 1))
        OMEGA = np.ascontiguousarray(X[NX - 4 :] * 1.01)
        D = np.zeros((ND, L))
        WIDE = np.zeros(L, dtype=np.int64)
        n = max(1, 20_000 // L)
        block = (X, XN, OMEGA, P, D, 1e-3, WIDE)
        steps(*block, 2)
        best = min(_timed(lambda b=block, n=n: steps(*b, n)) for _ in range(repeats))
        out.append(best / (2 * n * L) * 1e9)
    return out[0], out[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lanes", type=int, default=32, help="vehicles in the timed block (default 32)")
    ap.add_argument("--fma-pipes", type=int, default=2,
                    help="multiplies / FMAs a core issues a cycle (default 2)")  # fmt: skip
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()

    kernel, prep, sc = plant_step_kernel()
    simd, scalar = plant_step_loops(kernel)
    hz = clock_hz()
    block_ns, one_ns = step_times(kernel, prep, args.lanes, args.repeats)
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    lanes = simd.doubles_per_op * max(1, round(simd.fp / max(scalar.fp, 1)))
    print(f"plant step of {kernel.MODEL_MODULE}, {kernel.INTEGRATOR}, {kernel.MOTOR_MODULE} "
          f"({kernel.LANES}-lane blocks); load average {load}")  # fmt: skip
    print(f"clock (dependent integer chain): {hz / 1e9:.2f} GHz")
    print()
    print("| loop body | vehicles a pass | instructions | FP mul/FMA | FP add/sub/div | spill stores "
          "| spill loads | stack operands |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, c, v in (("SIMD (a block)", simd, lanes), ("scalar (one vehicle)", scalar, 1)):
        print(f"| {name} | {v} | {c.instructions} | {c.mul_fma} | {c.add_other} | {c.spill_stores} "
              f"| {c.spill_loads} | {c.stack_operands} |")  # fmt: skip
    print()
    per = 1e9 / hz
    print(f"| per vehicle-step | FP operations (mul/FMA) | floor: mul/FMA over {args.fma_pipes} pipes "
          "| measured | measured / floor | instructions a cycle |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|")
    for name, c, v, ns in (
        (f"block of {args.lanes}", simd, lanes, block_ns),
        ("one vehicle, steps chained", scalar, 1, one_ns),
    ):
        floor = c.mul_fma / v / args.fma_pipes * per
        ipc = c.instructions / v / (ns / per)
        print(f"| {name} | {c.fp / v:.0f} ({c.mul_fma / v:.0f}) | {floor:.1f} ns | {ns:.1f} ns "
              f"| {ns / floor:.2f} | {ipc:.2f} |")  # fmt: skip

if __name__ == "__main__":
    main()
