"""One vehicle as a block of one lane: the kernel's own functions, driven from Python.

The adaptive integrator and the closed-loop analysis step a single vehicle from Python;
they use the compiled functions of the flight shape's kernel (the same control update,
plant step, projection and output rows as the batch loop), on (rows, 1) work arrays.
"""

from __future__ import annotations

import numpy as np

from ..layout import NC, ND, NG, NI, NP, NR, NX


class OneVehicle:
    """The work arrays of one vehicle (columns of one lane) and its kernel module.

    x (NX, 1) the state in the model's coordinates (the motor slots as the motor form keeps
    them); integ (NI, 1) the controller state (loop integrators, values kept between
    updates); omega (4, 1) rotor speed commands [rad/s]; the other arrays as in the kernel.
    """

    def __init__(self, model: str, controller: str, actuation: str, integrator: str,
                 x0: np.ndarray, params: np.ndarray, gains: np.ndarray,
                 motor: str = "speed-lag", aero: str = "off", contact: str = "off") -> None:  # fmt: skip
        from .codegen import kernel_module

        self.kernel = kernel_module(model, controller, actuation, integrator, motor, aero=aero,
                                    contact=contact)  # fmt: skip
        self.x = np.ascontiguousarray(np.asarray(x0, dtype=float).reshape(NX, 1).copy())
        self.p = np.ascontiguousarray(np.asarray(params, dtype=float).reshape(NP, 1))
        self.g = np.ascontiguousarray(np.asarray(gains, dtype=float).reshape(NG, 1))
        self.c = np.zeros((NC, 1))
        self.ref = np.zeros((NR, 1))
        self.integ = np.zeros((NI, 1))
        self._integ_new = np.zeros((NI, 1))
        self.request = np.zeros((4, 1))
        self.att_ref = np.full((4, 1), np.nan)
        self.omega = np.zeros((4, 1))
        self.throttle = np.full((4, 1), np.nan)
        self.sat = np.zeros((4, 1), dtype=np.uint8)
        self.dist = np.zeros((ND, 1))
        self._xt = np.zeros((NX, 1))
        self._wide = np.zeros(1, dtype=np.int64)

    def control(self, ref: np.ndarray, dt_ctrl: float) -> None:
        """One controller update on the references ref (NR,) [controller period dt_ctrl s]."""
        self.ref[:, 0] = ref
        self.kernel.control_step(
            self.x, self.c, self.ref, self.g, self.integ, self._integ_new, self.p, float(dt_ctrl),
            self.request, self.att_ref, self.omega, self.throttle, self.sat,
        )  # fmt: skip

    def set_disturbance(self, d: np.ndarray) -> None:
        """The disturbance (ND,) held from now on."""
        self.dist[:, 0] = d

    def plant_step(self, h: float) -> None:
        """One fixed step of the shape's integrator by h [s], then the projection."""
        self.kernel.plant_step(self.x, self._xt, self.omega, self.p, self.dist, float(h), self._wide)
        self.x, self._xt = self._xt, self.x
        self.kernel.project(self.x, self.p)

    def derivative(self, x: np.ndarray) -> np.ndarray:
        """dx/dt (NX,) at the state x (NX,) with the held commands and disturbance."""
        out = np.empty((NX, 1))
        self.kernel.derivative(np.ascontiguousarray(x.reshape(NX, 1)), self.omega, self.p, self.dist, out)
        return out[:, 0]

    def project(self, x: np.ndarray) -> np.ndarray:
        """x (NX,) projected (unit quaternion, ground), as a new array."""
        X = np.ascontiguousarray(np.asarray(x, dtype=float).reshape(NX, 1).copy())
        self.kernel.project(X, self.p)
        return X[:, 0]

    def status(self, x: np.ndarray) -> int:
        """STATUS_OK, STATUS_DIVERGED or STATUS_SINGULAR of a state x (NX,)."""
        st = np.zeros(1, dtype=np.int64)
        self.kernel.state_status(np.ascontiguousarray(np.asarray(x, dtype=float).reshape(NX, 1)), st)
        return int(st[0])

    def record(self, out, row: int) -> None:
        """Write output row ``row`` of vehicle 0 of ``out`` (rotorlab.sim.outputs.Outputs)."""
        self.kernel.record_row(
            out, 0, 1, row, self.x, self.c, self.p, self.dist, self.omega, self.throttle, self.request,
            self.att_ref, self.sat, np.ones(1, dtype=np.bool_),
        )  # fmt: skip
