"""No controller: the references are the motor-stage commands themselves (% throttle,
rotor speeds [rad/s] or a wrench, as the scenario's actuation says)."""

from __future__ import annotations

import numpy as np

from ..dynamics.jit import block_jit


@block_jit
def update(C, REF, G, INTEG, INTEG_NEW, P, dt, REQ, ATT):
    """REQ = the first four reference channels; ATT = NaN (no inner loop)."""
    for j in range(C.shape[1]):
        for i in range(4):
            REQ[i, j] = REF[i, j]
            ATT[i, j] = np.nan
