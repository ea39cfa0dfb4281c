"""One env step of a whole batch: a single call of the flight shape's kernel over all N
environments, on a pool of threads kept for the batch's life (each a slice of the batch:
rotorlab.sim.threads.slices), into outputs allocated once (without rows: the kernel records
nothing, the step keeps only where the flights end)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from types import ModuleType

import numpy as np

from ..sim.outputs import Outputs, SensorInputs, allocate_outputs, no_sensors
from ..sim.threads import sens_rows, slices


class Stepper:
    """Flies n vehicles by n_steps plant steps of dt [s] per call, the controller every
    ctrl_every steps; ``out`` (rotorlab.sim.outputs.Outputs) holds the last call's ends
    (out.x_end (n, NX), out.integ_end (n, NI), out.status (n,))."""

    def __init__(self, kernel: ModuleType, n: int, dt: float, n_steps: int, ctrl_every: int,
                 threads: int | None = None, out: Outputs | None = None) -> None:  # fmt: skip
        self.kernel = kernel
        self.n = n
        self.args = (float(dt), int(n_steps), int(ctrl_every), int(n_steps) + 1)
        self.out = allocate_outputs(n, 0, n_steps) if out is None else out
        self.stop = np.zeros(1, dtype=np.int64)
        self.sens = no_sensors()
        self.bounds = slices(n, kernel.LANES, threads)
        self.parts = [Outputs(*(a[lo:hi] for a in self.out)) for lo, hi in self.bounds]
        self.pool = ThreadPoolExecutor(max_workers=len(self.bounds)) if len(self.bounds) > 1 else None

    def fly(self, x: np.ndarray, integ: np.ndarray, params: np.ndarray, gains: np.ndarray, refs: np.ndarray,
            dist: np.ndarray, sens: SensorInputs | None = None) -> Outputs:  # fmt: skip
        """One call: x (n, NX), integ (n, NI), params (n, NP), gains (n, NG), refs (n, 1, NR),
        dist (n, 1, ND); sens: the sensor inputs (None: no sensors). Returns the outputs
        (overwritten by the next call)."""
        run = self.kernel.run
        sens = self.sens if sens is None else sens
        if self.pool is None:
            run(x, integ, params, gains, refs, dist, *self.args, self.out, self.stop, sens)
            return self.out
        futures = [
            self.pool.submit(run, x[lo:hi], integ[lo:hi], params[lo:hi], gains[lo:hi], refs[lo:hi],
                             dist[lo:hi], *self.args, part, self.stop, sens_rows(sens, lo, hi))  # fmt: skip
            for (lo, hi), part in zip(self.bounds, self.parts, strict=True)
        ]
        try:
            for f in futures:
                f.result()
        except BaseException:
            self.stop[0] = 1
            for f in futures:
                f.exception()  # wait for every slice before the arrays are touched again
            self.stop[0] = 0
            raise
        return self.out

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True)
            self.pool = None
