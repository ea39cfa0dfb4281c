"""Named indices of the flat arrays the compiled kernel works on.

The kernel steps a batch of N vehicles held in plain float64 arrays; these constants
name every slot so that no code indexes by a bare number. Module-level ints are
compile-time constants to numba. Models and controllers are listed in their registries
(rotorlab.dynamics.registry, rotorlab.control.registry).

State (N, NX), the same width for every model so that one kernel serves them all:

=========  ====================================================================
slots      meaning
=========  ====================================================================
0..2       position in the world frame x, y, z [m]
3..6       attitude: Euler phi, theta, psi [rad] in 3..5 (slot 6 unused, zero) or,
           for the quaternion model, q0..q3 in 3..6
7..9       velocity: body u, v, w [m/s] (body-frame and quaternion models) or world
           x_dot, y_dot, z_dot [m/s] (hybrid, simplified, hover-linear)
10..12     rates: body p, q, r [rad/s] (body-frame, hybrid, quaternion) or Euler
           rates phi_dot, theta_dot, psi_dot [rad/s] (simplified, hover-linear)
13..16     rotor speeds Omega_1..4 [rad/s]
=========  ====================================================================
"""

from __future__ import annotations

# --- state -------------------------------------------------------------------------
S_POS = 0
S_ATT = 3
S_VEL = 7
S_RATE = 10
S_ROTOR = 13
NX = 17

# canonical output state (12): x y z phi theta psi u v w p q r
NC = 12

# --- vehicle parameters (N, NP) ---------------------------------------------------
P_MASS = 0  # kg
P_G = 1  # m/s^2
P_J = 2  # 9 entries, row-major, kg m^2
P_JINV = 11  # 9 entries, row-major
P_JTP = 20  # rotor inertia kg m^2 (zero when the gyroscopic torque is off)
P_MIX = 21  # 16 entries: allocation matrix A, [U1..U4] = A [Omega_i^2], row-major
P_MIXINV = 37  # 16 entries: A^-1, row-major
P_SPIN = 53  # 4 entries: +1 counter-clockwise seen from above, -1 clockwise
P_TAU = 57  # motor time constant s (0: rotor speed follows its command at once)
P_WMIN = 58  # rotor speed limits rad/s
P_WMAX = 59
P_CR = 60  # throttle map slope, rad/s per % throttle
P_B = 61  # throttle map offset, rad/s
P_CUTOFF = 62  # % throttle below which the motor stops
P_DRAG = 63  # 6 entries: k1 k2 k3 [N s/m], k4 k5 [N s], k6 [N m s]
P_ARM = 69  # arm length L [m] that multiplies k4, k5
P_THRMIX = 70  # 16 entries: % throttle mixer, [mc_i] = M [Z, phi, theta, psi]
P_CT = 86  # thrust coefficient N/(rad/s)^2
P_GROUND = 87  # 1: a rough ground at z = 0 (the Quad-Sim kit's), 0: none
P_DESAT = 88  # inverse mixer: 0 plain clipping, 1 attitude priority (collective first)
P_INV_MASS = 89  # 1 / mass [1/kg] (the kernel multiplies: a division costs ~10 multiplies)
P_INV_TAU = 90  # 1 / tau_m [1/s], 0 for instantaneous motors
NP = 91

# --- disturbance columns (N or 1, T, ND) ------------------------------------------
D_FORCE_W = 0  # force in world axes [N], 3 columns
D_FORCE_B = 3  # force in body axes [N], 3 columns
D_TORQUE_B = 6  # torque in body axes [N m], 3 columns
D_WIND_W = 9  # wind velocity in world axes [m/s], 3 columns (drag acts on air-relative velocity)
ND = 12

# --- controller gains -----------------------------------------------------------
# gains (N, NG): per loop (roll, pitch, yaw, altitude) kp, ki, kd, integrator limit
G_LOOP = 0  # loop l occupies G_LOOP + 4 l .. + 3
G_KP = 0
G_KI = 1
G_KD = 2
G_ILIM = 3
G_HOVER = 16  # Quad-Sim: hover throttle offset %; Canal: hover speed Omega_0 rad/s
G_POS_KP = 17  # position loop PD, rad per m
G_POS_KD = 18  # rad per m/s
G_TILT = 19  # attitude command limit rad (position loop, cascade)
G_LQR = 20  # 48 entries: LQR gain K (4, 12) row-major, dU = -K e
G_SE3_KX = 68  # 3 entries: position gain per axis [N/m]
G_SE3_KV = 71  # 3 entries: velocity gain [N s/m]
G_SE3_KR = 74  # 3 entries: attitude gain [N m/rad]
G_SE3_KW = 77  # 3 entries: angular-rate gain [N m s/rad]
G_CAS_POS = 80  # 2 entries: position P, horizontal / vertical [1/s]
G_CAS_VEL = 82  # 4 entries: velocity kp_xy, ki_xy, kp_z, ki_z [1/s, 1/s^2]
G_CAS_VMAX = 86  # 2 entries: velocity limits horizontal / vertical [m/s]
G_CAS_AMAX = 88  # horizontal acceleration limit [m/s^2]
G_CAS_ATT = 89  # 3 entries: attitude P [1/s] (roll, pitch, yaw)
G_CAS_RATE_KP = 92  # 3 entries: rate P [1/s], torque = J (kp e_rate - kd rate_dot)
G_CAS_RATE_MAX = 95  # 3 entries: rate limits [rad/s]
NG = 98

# references of the closed loops (N or 1, K, NR): four channels, then velocity and
# acceleration feed-forward in world axes (zero unless a trajectory gives them)
R_ROLL, R_PITCH, R_YAW, R_ALT = 0, 1, 2, 3  # attitude / altitude loops
R_X, R_Y = 0, 1  # the position loops read x, y, psi, z: x in 0, y in 1, psi 2, z 3
R_VEL = 4  # 3 entries [m/s]
R_ACC = 7  # 3 entries [m/s^2]
NR = 10

# status
STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_SINGULAR = 2
STATUS_NAMES = {STATUS_OK: "ok", STATUS_DIVERGED: "diverged", STATUS_SINGULAR: "euler-singularity"}
