"""The Quad-Sim kit's attitude + altitude PID, in % throttle through the % mixer.

References: phi*, theta*, psi* [rad], z* [m]. Each loop is kp e + ki int(e) - kd rate
(rotorlab.control.pid); the altitude output adds the hover throttle offset, and the
throttle mixer M (P_THRMIX) maps [Z, roll, pitch, yaw] to the four motor throttles [%].
"""

from __future__ import annotations

from ..dynamics.common import inline
from ..dynamics.jit import block_jit
from ..layout import G_HOVER, P_THRMIX
from .pid import attitude_altitude_loops


@inline
def throttle_mix(C, ref_phi, ref_theta, ref_psi, ref_z, G, INTEG, P, dt, REQ, ATT, j):
    """The four loops of lane j tracking phi*, theta*, psi* [rad], z* [m], mixed into
    % throttle in REQ[:, j]; the references go to ATT[:, j]."""
    o_alt, o_roll, o_pitch, o_yaw = attitude_altitude_loops(
        C, ref_phi, ref_theta, ref_psi, ref_z, G, INTEG, dt, j
    )
    z = o_alt + G[G_HOVER, j]
    M = P_THRMIX  # rows written out: a loop over the motors here stops vectorisation
    REQ[0, j] = P[M, j] * z + P[M + 1, j] * o_roll + P[M + 2, j] * o_pitch + P[M + 3, j] * o_yaw
    REQ[1, j] = P[M + 4, j] * z + P[M + 5, j] * o_roll + P[M + 6, j] * o_pitch + P[M + 7, j] * o_yaw
    REQ[2, j] = P[M + 8, j] * z + P[M + 9, j] * o_roll + P[M + 10, j] * o_pitch + P[M + 11, j] * o_yaw
    REQ[3, j] = P[M + 12, j] * z + P[M + 13, j] * o_roll + P[M + 14, j] * o_pitch + P[M + 15, j] * o_yaw
    ATT[0, j] = ref_phi
    ATT[1, j] = ref_theta
    ATT[2, j] = ref_psi
    ATT[3, j] = ref_z


@block_jit
def update(C, REF, G, INTEG, P, dt, REQ, ATT):
    """One controller update of a block: C (NC, L) measured canonical state, REF (NR, L)
    references, G (NG, L) gains, INTEG (4 L,) loop integrators, lane j's at 4 j .. 4 j + 3
    (advanced in place),
    P (NP, L) vehicles, dt the controller period [s]; writes REQ (4, L) % throttle and
    ATT (4, L) the references the loops tracked."""
    for j in range(C.shape[1]):
        throttle_mix(C, REF[0, j], REF[1, j], REF[2, j], REF[3, j], G, INTEG, P, dt, REQ, ATT, j)
