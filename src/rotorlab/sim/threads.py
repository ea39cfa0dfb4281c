"""A batch over the cores: slices of the batch, one per thread, through a kernel's ``run``
(compiled with ``nogil``, so the threads run at once). The slices are as even as whole groups
of :data:`SLICE_LANES` vehicles allow (each thread flies its slice block after block).

numba's own ``parallel=True`` would do the same, but compiling its parallel loop doubled
the time of a kernel's first compilation (measured: 8.6 s against 4.5 s for the demo's
shape); slices of the batch on Python threads cost nothing to compile, and the threads
are started once per process and kept.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor
from types import ModuleType

import numpy as np

from ..layout import NI
from .outputs import Outputs, SensorInputs, no_sensors

#: a flight of one slice and at most this many vehicle-steps (a tenth of a second or so) is
#: flown on the calling thread: handing it to a worker and waiting for it cost a 1-step
#: flight 70-90 of its 80-100 us, and the demo's 10 s flight some 0.1-0.3 ms; a Ctrl-C
#: meanwhile waits for it to end
INLINE_VEHICLE_STEPS = 200_000

#: the vehicles of every slice but the last are a multiple of this: the doubles of the widest
#: SIMD vector (AVX-512), so that only the batch's own end leaves lanes to scalar code. Slices
#: of whole blocks of 32 left a batch of 100 on two threads 64 vehicles and 36 (and one of 33,
#: 32 and 1); now they get 56 and 44 (24 and 9)
SLICE_LANES = 8

_pools: dict[int, ThreadPoolExecutor] = {}
_pools_lock = threading.Lock()


def _pool(k: int) -> ThreadPoolExecutor:
    """The process's pool for k slices at once, started on first use and kept (starting threads
    anew for every flight cost a short flight a tenth of its time)."""
    with _pools_lock:
        pool = _pools.get(k)
        if pool is None:
            pool = _pools[k] = ThreadPoolExecutor(max_workers=k, thread_name_prefix="rotorlab-fly")
        return pool


def worker_count() -> int:
    """Threads a batch uses: the CPUs this process may run on (NUMBA_NUM_THREADS caps it)."""
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        n = os.cpu_count() or 1
    cap = os.environ.get("NUMBA_NUM_THREADS")
    return max(1, min(n, int(cap))) if cap and cap.isdigit() else max(1, n)


def slices(n: int, lanes: int, threads: int | None = None) -> list[tuple[int, int]]:
    """The vehicle ranges (lo, hi) a batch of n is flown in, one a thread: as many as ``threads``
    (default :func:`worker_count`) but at most one per block of ``lanes``, as even as whole
    groups of SLICE_LANES allow."""
    n_blocks = -(-n // lanes)
    k = max(1, min(threads or worker_count(), n_blocks))
    per = max(SLICE_LANES, -(-n // (k * SLICE_LANES)) * SLICE_LANES)
    return [(lo, min(lo + per, n)) for lo in range(0, n, per)] or [(0, 0)]


def _rows(a: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """Rows lo..hi of a per-vehicle array, or the array itself when it is shared (1 row)."""
    return a if a.shape[0] == 1 else a[lo:hi]


def sens_rows(sens: SensorInputs, lo: int, hi: int) -> SensorInputs:
    """The sensor inputs of vehicles lo..hi (the shared ones as they are)."""
    return SensorInputs(_rows(sens.params, lo, hi), _rows(sens.seed, lo, hi), sens.every, sens.delay,
                        _rows(sens.est, lo, hi), sens.step0, sens.sb0[lo:hi], sens.hold0[lo:hi],
                        sens.e0[lo:hi], _rows(sens.k0, lo, hi))  # fmt: skip


def fly(kernel: ModuleType, x0: np.ndarray, params: np.ndarray, gains: np.ndarray, refs: np.ndarray,
        dist: np.ndarray, dt: float, n_steps: int, ctrl_every: int, record_every: int, out: Outputs,
        threads: int | None = None, sens: SensorInputs | None = None,
        integ0: np.ndarray | None = None) -> None:  # fmt: skip
    """Fly the batch (arguments of the kernel's ``run``) on ``threads`` threads (default:
    :func:`worker_count`), each a slice of it (:func:`slices`); ``sens``: the sensor inputs (None:
    no sensors); ``integ0`` (N or 1, NI): the controller states to start from (None: zeros,
    a new flight).

    The calling thread only waits, so that Ctrl-C reaches it at once: on KeyboardInterrupt
    (or any exception) it raises the kernel's stop flag, the flights end within a few
    hundred steps with status 'interrupted' and their rows so far, and the exception goes on.
    A short flight of one slice (:data:`INLINE_VEHICLE_STEPS`) is flown on the calling thread
    instead: a Ctrl-C during it is raised when it ends, its outputs whole.
    """
    sens = no_sensors() if sens is None else sens
    integ0 = np.zeros((1, NI)) if integ0 is None else np.ascontiguousarray(integ0, dtype=float)
    n = x0.shape[0]
    args = (dt, n_steps, ctrl_every, record_every)
    stop = np.zeros(1, dtype=np.int64)
    bounds = slices(n, kernel.LANES, threads)
    if len(bounds) == 1 and n * n_steps <= INLINE_VEHICLE_STEPS:
        # a short flight on one thread: flown here (a Ctrl-C meanwhile is raised as it returns,
        # its outputs whole)
        kernel.run(x0, integ0, params, gains, refs, dist, *args, out, stop, sens)
        return

    done = [threading.Event() for _ in bounds]

    def one(i: int) -> None:
        lo, hi = bounds[i]
        try:
            part = out if (lo, hi) == (0, n) else Outputs(*(a[lo:hi] for a in out))
            s = sens_rows(sens, lo, hi)
            kernel.run(x0[lo:hi], _rows(integ0, lo, hi), params[lo:hi], _rows(gains, lo, hi),
                       _rows(refs, lo, hi), _rows(dist, lo, hi), *args, part, stop, s)  # fmt: skip
        finally:
            done[i].set()

    pool = _pool(len(bounds))
    futures = [pool.submit(one, i) for i in range(len(bounds))]
    try:
        for future in futures:
            future.result()
    except BaseException:
        stop[0] = 1
        for slice_done in done:  # every slice ends within a few hundred steps: the outputs are whole
            slice_done.wait()
        raise
