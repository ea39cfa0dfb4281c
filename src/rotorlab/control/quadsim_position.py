"""The Quad-Sim position loop over the kit's attitude/altitude PID.

References: x*, y* [m], psi* [rad], z* [m]. The world position error and velocity are
rotated by psi into body-yaw axes; theta* = kp e_x - kd v_x (nose down moves +x),
phi* = -(kp e_y - kd v_y) (lecture eq 46: y_dd = -g phi), both limited to +-tilt; the
PID then tracks phi*, theta*, psi*, z* in % throttle.
"""

from __future__ import annotations

from ..dynamics.jit import block_jit
from ..dynamics.trig import sincos
from ..layout import C_PSI, C_X, C_Y, G_POS_KD, G_POS_KP, G_TILT
from .pid import clip, world_velocity
from .quadsim_pid import track


@block_jit
def update(C, REF, G, INTEG, INTEG_NEW, P, dt, REQ, ATT):
    """One controller update of a block (arguments as rotorlab.control.quadsim_pid.update)."""
    for j in range(C.shape[1]):
        sp, cp = sincos(C[C_PSI, j])
        ex, ey = REF[0, j] - C[C_X, j], REF[1, j] - C[C_Y, j]
        vx, vy, _ = world_velocity(C, j)
        ebx = cp * ex + sp * ey
        eby = -sp * ex + cp * ey
        vbx = cp * vx + sp * vy
        vby = -sp * vx + cp * vy
        kp, kd, tilt = G[G_POS_KP, j], G[G_POS_KD, j], G[G_TILT, j]
        ATT[0, j] = clip(-(kp * eby - kd * vby), tilt)
        ATT[1, j] = clip(kp * ebx - kd * vbx, tilt)
        ATT[2, j] = REF[2, j]
        ATT[3, j] = REF[3, j]
    track(C, ATT, G, INTEG, INTEG_NEW, P, dt, REQ)
