"""The Quad-Sim position loop over the kit's attitude/altitude PID.

References: x*, y* [m], psi* [rad], z* [m]. The world position error and velocity are
rotated by psi into body-yaw axes; theta* = kp e_x - kd v_x (nose down moves +x),
phi* = -(kp e_y - kd v_y) (lecture eq 46: y_dd = -g phi), both limited to +-tilt; the
PID then tracks phi*, theta*, psi*, z* in % throttle.
"""

from __future__ import annotations

from ..dynamics.jit import block_jit
from ..dynamics.trig import sincos
from ..layout import G_POS_KD, G_POS_KP, G_TILT
from .pid import clip, world_velocity
from .quadsim_pid import throttle_mix


@block_jit
def update(C, REF, G, INTEG, P, dt, REQ, ATT):
    """One controller update of a block (arguments as rotorlab.control.quadsim_pid.update)."""
    for j in range(C.shape[1]):
        sp, cp = sincos(C[5, j])
        ex, ey = REF[0, j] - C[0, j], REF[1, j] - C[1, j]
        vx, vy, _ = world_velocity(C, j)
        ebx = cp * ex + sp * ey
        eby = -sp * ex + cp * ey
        vbx = cp * vx + sp * vy
        vby = -sp * vx + cp * vy
        kp, kd, tilt = G[G_POS_KP, j], G[G_POS_KD, j], G[G_TILT, j]
        phi_ref = clip(-(kp * eby - kd * vby), tilt)
        theta_ref = clip(kp * ebx - kd * vbx, tilt)
        throttle_mix(C, phi_ref, theta_ref, REF[2, j], REF[3, j], G, INTEG, P, dt, REQ, ATT, j)
