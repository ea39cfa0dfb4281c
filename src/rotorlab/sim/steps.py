"""Array arithmetic the flight loop does between its block functions, vectorised.

The integrators' stages and updates are part of the fused plant step
(:mod:`rotorlab.sim.kernel_template`, rotorlab.dynamics.lane); what is left here is the copy of
a block's rows. A block of one lane (a single vehicle) takes a loop of its own: the lane
loop, vectorised for many lanes, would cost its set-up once per row for a single element.
"""

from __future__ import annotations

from ..dynamics.jit import block_jit


@block_jit
def copy(A, B):
    """B[:] = A (both (rows, L))."""
    if A.shape[1] == 1:
        for n in range(A.shape[0]):
            B[n, 0] = A[n, 0]
        return
    for n in range(A.shape[0]):
        for j in range(A.shape[1]):
            B[n, j] = A[n, j]
