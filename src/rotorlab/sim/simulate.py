"""simulate(): a Scenario through the compiled kernel, into a :class:`~rotorlab.output.result.Result`.

A single run is a batch of one: :func:`rotorlab.sim.pack.prepare` builds the kernel's
arrays for one scenario and :func:`run_prepared` flies any number of prepared rows
together. The adaptive integrator is its own path (:mod:`rotorlab.sim.adaptive`).
"""

from __future__ import annotations

import numpy as np

from ..layout import NBO, ND, NEO, NH
from ..output.result import Result
from ..scenario.build import Scenario
from .outputs import Outputs, SensorInputs, allocate_outputs, blank_unwritten, no_sensors
from .pack import Prepared, prepare, result_from_outputs


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a flight: the kernel stopped every vehicle where it was.

    ``outputs``: the batch's kernel outputs (status 'interrupted' for the vehicles that were
    still flying, their rows so far kept); ``result``: the Result of a single run
    (:func:`simulate`), else None.
    """

    def __init__(self, outputs: Outputs, result: Result | None = None) -> None:
        super().__init__("interrupted")
        self.outputs = outputs
        self.result = result


def run_prepared(scenario: Scenario, rows: list[Prepared]) -> Outputs:
    """Fly prepared rows (all sharing ``scenario``'s model, controller, steps) in one batch.

    Returns the kernel outputs (rotorlab.sim.outputs.Outputs), each (N, R, ...). Ctrl-C
    raises :class:`Interrupted` holding the outputs flown so far.
    """
    from . import threads
    from .codegen import kernel_module

    n = len(rows)
    n_steps = scenario.n_steps
    rec = scenario.record_every
    n_rows = n_steps // rec + 1
    refs = _stack_shared([r.refs for r in rows])
    # a constant disturbance (T = 1) spreads over the steps of a batch that has others
    n_t = max(r.dist.shape[0] for r in rows)
    dist = _stack_shared(
        [r.dist if r.dist.shape[0] == n_t else np.broadcast_to(r.dist, (n_t, ND)) for r in rows]
    )
    gains = _stack_shared([r.gains for r in rows])
    sensed = scenario.sensors is not None
    out = allocate_outputs(n, n_rows, n_steps, NH if sensed else 0, NEO if scenario.estimator else 0,
                           NBO if scenario.battery else 0, blank=False)  # fmt: skip
    kernel = kernel_module(*scenario.kernel_shape)
    x0 = np.ascontiguousarray(np.stack([r.x0 for r in rows]))
    params = np.ascontiguousarray(np.stack([r.params for r in rows]))
    steps = (float(scenario.dt_s), int(n_steps), int(scenario.ctrl_every), int(rec))
    sens = no_sensors()
    if sensed:
        sens = SensorInputs(
            params=_stack_shared([r.sensor_params for r in rows]),
            seed=np.array([r.seed for r in rows], dtype=np.uint64),
            every=np.array(scenario.sensors.every, dtype=np.int64),
            delay=np.array(scenario.sensors.delay, dtype=np.int64),
            est=_stack_shared([r.est_params for r in rows]) if scenario.estimator else np.zeros((1, 0)),
        )  # fmt: skip
    try:
        threads.fly(kernel, x0, params, gains, refs, dist, *steps, out, sens=sens)
    except KeyboardInterrupt:
        blank_unwritten(out)
        raise Interrupted(out) from None
    blank_unwritten(out)
    return out


def _stack_shared(arrays: list[np.ndarray]) -> np.ndarray:
    """Stack per-row arrays, sharing one copy (leading axis 1) when all rows are equal."""
    first = arrays[0]
    if all(a is first or (a.shape == first.shape and np.array_equal(a, first)) for a in arrays):
        return np.ascontiguousarray(first[None, ...])
    return np.ascontiguousarray(np.stack(arrays))


def simulate(scenario: Scenario) -> Result:
    """Fly one scenario; a run that stops early returns what it flew, with its status."""
    if scenario.integrator == "adaptive":
        from .adaptive import simulate_adaptive

        return simulate_adaptive(scenario)
    prepared = prepare(scenario)
    try:
        out = run_prepared(scenario, [prepared])
    except Interrupted as stop:
        result = result_from_outputs(scenario, stop.outputs, 0, prepared.refs)
        raise Interrupted(stop.outputs, result) from None
    return result_from_outputs(scenario, out, 0, prepared.refs)
