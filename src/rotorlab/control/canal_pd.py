"""Canal's PD in torque form (Canal eq 13-15) with the altitude loop on rotor speed.

References: phi*, theta*, psi* [rad], z* [m]. The attitude loops give the torques
U2..U4 [N m]; the altitude loop gives a rotor speed around the hover speed Omega_0
(G_HOVER, eq 16), so U1 = (sum of the mixer's thrust row) Omega^2. Output: a wrench.
"""

from __future__ import annotations

from ..dynamics.jit import block_jit
from ..layout import G_HOVER, P_MIX
from .pid import attitude_altitude_loops


@block_jit
def update(C, REF, G, INTEG, INTEG_NEW, P, dt, REQ, ATT):
    """One controller update of a block (arguments as rotorlab.control.quadsim_pid.update);
    writes REQ (4, L) the wrench U1 [N], U2..U4 [N m]."""
    for j in range(C.shape[1]):
        o_alt, o_roll, o_pitch, o_yaw = attitude_altitude_loops(
            C, REF[0, j], REF[1, j], REF[2, j], REF[3, j], G, INTEG, INTEG_NEW, dt, j
        )
        om_t = max(o_alt + G[G_HOVER, j], 0.0)
        thrust_row = P[P_MIX, j] + P[P_MIX + 1, j] + P[P_MIX + 2, j] + P[P_MIX + 3, j]
        REQ[0, j] = thrust_row * om_t * om_t
        REQ[1, j] = o_roll
        REQ[2, j] = o_pitch
        REQ[3, j] = o_yaw
        for i in range(4):
            ATT[i, j] = REF[i, j]
