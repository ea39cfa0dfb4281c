"""Start-up of the command line: answers that must come at once, and the first flight.

Times (wall clock, best of ``--repeats`` fresh processes each):
- ``rotorlab --help``, ``rotorlab vehicle quadsim-plus``, an input error
  (``rotorlab vehicle no-such-name``) and ``import rotorlab``;
- ``rotorlab run examples/quadsim_demo.toml --no-plots`` with a warm kernel cache;
- the same run in a fresh, empty cache (``XDG_CACHE_HOME`` pointed at a new folder), i.e.
  what the first flight of a shape costs: generating and compiling its kernel (once).

Run: .venv/bin/python benchmarks/bench_startup.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
ROTORLAB = str(BIN / "rotorlab")


def timed(cmd: list[str], env: dict[str, str] | None = None) -> tuple[float, int]:
    t = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t, proc.returncode


def best(cmd: list[str], repeats: int, env: dict[str, str] | None = None) -> tuple[float, int]:
    runs = [timed(cmd, env) for _ in range(repeats)]
    return min(r[0] for r in runs), runs[-1][1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    out = Path(tempfile.mkdtemp(prefix="rotorlab-bench-"))
    demo = ["run", "examples/quadsim_demo.toml", "--no-plots", "--out", str(out / "demo")]
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    rows = [
        ("rotorlab --help", [ROTORLAB, "--help"]),
        ("rotorlab vehicle quadsim-plus", [ROTORLAB, "vehicle", "quadsim-plus"]),
        ("rotorlab vehicle no-such-name (input error)", [ROTORLAB, "vehicle", "no-such-name"]),
        ("python -c 'import rotorlab'", [sys.executable, "-c", "import rotorlab"]),
    ]
    timed([ROTORLAB, *demo])  # warms the kernel cache of the demo's shape
    for name, cmd in rows:
        t, rc = best(cmd, args.repeats)
        print(f"{name:52s} {t:6.2f} s  (exit {rc})")
    t, rc = best([ROTORLAB, *demo], args.repeats)
    print(f"{'rotorlab run quadsim_demo.toml --no-plots, warm cache':52s} {t:6.2f} s  (exit {rc})")
    cache = Path(tempfile.mkdtemp(prefix="rotorlab-cache-"))
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    env.pop("NUMBA_CACHE_DIR", None)
    t, rc = timed([ROTORLAB, *demo], env)
    print(f"{'the same run in a fresh cache (generate + compile)':52s} {t:6.2f} s  (exit {rc})")
    t, rc = timed([ROTORLAB, *demo], env)
    print(f"{'... and again in that cache (now warm)':52s} {t:6.2f} s  (exit {rc})")
    shutil.rmtree(cache, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
