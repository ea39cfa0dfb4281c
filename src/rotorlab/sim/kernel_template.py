"""The source of every compiled kernel: one flight shape, blocks of vehicles in SIMD lanes.

:mod:`rotorlab.sim.codegen` writes a copy of this file per flight shape (model,
controller, actuation, motor, integrator, sensors, estimator, aero, contact, battery), with the ten
names of the shape block below set, and imports it: each copy's functions are compiled for that shape
alone, so the loop has no run-time dispatch, a fresh cache compiles only what a scenario
uses, and numba's on-disk cache serves every later process. Read as a module of its own it
is the shape of the Quad-Sim demo.

Per block of up to LANES vehicles (one column each): every ``ctrl_every`` plant steps
the controller reads the measured state and sets rotor speed commands, held until its
next update (zero-order hold); the plant is integrated at dt; every ``record_every``
steps one output row is written. A vehicle whose state turns non-finite or reaches the
Euler singularity stops there with its status; its rows up to that point are kept.

With sensors (a ``[sensors]`` table: the shape's sensor module is rotorlab.sensors.models,
else rotorlab.sensors.off, whose calls do nothing) each sensor samples the state at its
own period, before the controller's update of that step; its readings are held between
samples and recorded with each output row. With an estimator (an ``[estimator]`` table:
rotorlab.estimators) the estimate is updated from the readings right after they are taken,
the controller reads it instead of the truth where the vehicle flies on its estimate, and
it is recorded with each output row. With a battery (the scenario's ``battery = true``:
rotorlab.dynamics.battery, else rotorlab.dynamics.battery_off, whose calls do nothing) the
battery is solved for the power of the rotor speeds after each controller update, its
voltage sets the speed ceiling of the next update, and it advances with each plant step.
"""

from __future__ import annotations

import importlib

import numpy as np
from numba import njit

from rotorlab.dynamics import actuation as _actuation
from rotorlab.dynamics.common import NO_TRIG, euler_trig, inline, stage_trig
from rotorlab.dynamics.jit import block_jit, lane_step
from rotorlab.dynamics.lane import add_body_wrench, axpy, dist_of, put_state, rk4_sum, speeds_of, state_of
from rotorlab.dynamics.rotor_aero import ground_gain
from rotorlab.dynamics.trig import SMALL_ANGLE_RAD
from rotorlab.layout import (
    BS_STATUS,
    D_ROTOR_LOSS,
    EP_FEEDBACK,
    NC,
    ND,
    NEP,
    NG,
    NI,
    NP,
    NR,
    NX,
    P_AERO_FIRST,
    P_BATTERY_FIRST,
    P_CONTACT_FIRST,
    P_MIX,
    P_TAU,
    S_POS,
    S_ROTOR,
    STATUS_INTERRUPTED,
    STATUS_OK,
)
from rotorlab.sim import steps

# --- shape (rotorlab.sim.codegen replaces these nine lines) ---
MODEL_MODULE = "rotorlab.dynamics.body"
CONTROL_MODULE = "rotorlab.control.quadsim_pid"
ACTUATION = "throttle"
MOTOR_MODULE = "rotorlab.dynamics.speed_lag"
INTEGRATOR = "rk4"
SENSOR_MODULE = "rotorlab.sensors.off"
ESTIMATOR_MODULE = "rotorlab.estimators.none"
AERO = "off"
CONTACT = "off"
BATTERY = "off"
# --- end of shape ---

#: an NX-tuple of zeros (the start of a sum of stages)
ZERO_STATE = (0.0,) * NX

#: vehicles per block: the lanes of one loop, run four (AVX2) or eight (AVX-512) doubles at a
#: time. Each lane loop of a step costs its set-up once per block whatever the block's width,
#: about 190 ns a step in all for a block of 16 on the development machine (AMD EPYC, AVX2);
#: blocks of 32 halve that share (the hover-and-step batch on one thread, N = 1000: 120 ->
#: 112 ns per vehicle-step, 64 lanes 110); a block's work arrays (3.7 KB a lane, most of it
#: the parameter rows) stay well inside the L2 cache
LANES = 32
#: a flight looks at its stop flag every this many plant steps (a fraction of a millisecond)
STOP_CHECK_STEPS = 256

_model = importlib.import_module(MODEL_MODULE)
_motor = importlib.import_module(MOTOR_MODULE)
_sensors = importlib.import_module(SENSOR_MODULE)
motor_speed = _motor.rotor_speed
motor_state = _motor.state_of_speed
to_canonical = _model.to_canonical
project = _model.project
state_status = _model.status
control_update = importlib.import_module(CONTROL_MODULE).update
actuate = getattr(_actuation, ACTUATION)
copy = steps.copy
RK4 = INTEGRATOR == "rk4"
sensors_start, sensors_due, sensors_sample = _sensors.start, _sensors.due, _sensors.sample
record_sensors = _sensors.record
#: held readings, sensor state, noise keys and sensor parameter rows of a block (0 without sensors)
NH_S, NB_S, NK_S, NSP_S = _sensors.NH, _sensors.NB, _sensors.NK, _sensors.NSP
SENSED = NH_S > 0
_estimator = importlib.import_module(ESTIMATOR_MODULE)
estimator_start, estimator_update = _estimator.start, _estimator.update
estimator_view, record_estimate = _estimator.canonical, _estimator.record
#: estimator rows of a block and its settings rows (0 without an estimator)
NE_E = _estimator.NE
NEP_E = NEP if NE_E > 0 else 0
ESTIMATED = NE_E > 0

#: rotor aerodynamics, body drag and ground effect (rotorlab.dynamics.rotor_aero) in this shape
AERODYNAMIC = AERO == "on"

#: a battery (rotorlab.dynamics.battery) in this shape; its rows and output columns (0 without one)
BATTERED = BATTERY == "on"
_battery = importlib.import_module(f"rotorlab.dynamics.{'battery' if BATTERED else 'battery_off'}")
battery_start, battery_solve, battery_advance = _battery.start, _battery.solve, _battery.advance
battery_reset, record_battery = _battery.reset_lane, _battery.record
NB_B = _battery.NB

lane_model = _model.lane_derivative_trig
lane_canonical = _model.lane_canonical
motor_view, motor_rows = _motor.lane_view, _motor.lane_rows
#: the model reads the trigonometry of its Euler angles (the fused RK4 step takes its stages'
#: by angle addition from the step's start); a model that does not gets zeros it never reads
EULER_TRIG = _model.EULER_TRIG

if EULER_TRIG:
    lane_trig, lane_stage_trig = euler_trig, stage_trig
else:

    @inline
    def lane_trig(s):
        """Nothing to compute: this model reads no Euler angles."""
        return NO_TRIG

    @inline
    def lane_stage_trig(t, k, a):
        """Nothing to compute for a stage either, and no increment to check."""
        return t, 0.0


@lane_step
def lane_rates(s, t, u, P, d, j):
    """dX/dt (NX-tuple) of one lane (rotorlab.dynamics.lane: s its state, t the trigonometry of
    its Euler angles (rotorlab.dynamics.common.euler_trig), u its rotor speed commands, d its
    disturbance): the model sees the motor states as rotor speeds, and the motor writes its
    own rows."""
    return motor_rows(s, u, P, j, lane_model(motor_view(s, P, j), t, u, P, d, j))


if AERODYNAMIC:
    from rotorlab.dynamics.rotor_aero import lane_wrench as _aero_wrench

    _without_aero = lane_rates

    @lane_step
    def lane_rates(s, t, u, P, d, j):
        """dX/dt of a lane with the rotor aerodynamics and ground effect: their body force and
        torque, from the canonical state and the rotor speeds, added to the disturbance
        columns the model reads (rotorlab.dynamics.rotor_aero)."""
        v = motor_view(s, P, j)
        w = (v[S_ROTOR], v[S_ROTOR + 1], v[S_ROTOR + 2], v[S_ROTOR + 3])
        fx, fy, fz, mx, my, mz = _aero_wrench(lane_canonical(s), w, P, d, j)
        return _without_aero(s, t, u, P, add_body_wrench(d, fx, fy, fz, mx, my, mz), j)


#: the ground contact model (rotorlab.dynamics.ground_contact) in this shape
CONTACT_ON = CONTACT == "on"
#: the rows of a vehicle's parameter row this shape reads: the optional effects' groups lie at
#: its end (aero, contact, battery), a shape copies up to the last it has (the rest stay 0)
NP_SHAPE = (NP if BATTERED else P_BATTERY_FIRST if CONTACT_ON else P_CONTACT_FIRST if AERODYNAMIC
            else P_AERO_FIRST)  # fmt: skip
assert P_AERO_FIRST < P_CONTACT_FIRST < P_BATTERY_FIRST < NP

if CONTACT_ON:
    from rotorlab.dynamics.ground_contact import lane_wrench as _contact_wrench

    _free_rates = lane_rates

    @lane_step
    def lane_rates(s, t, u, P, d, j):
        """dX/dt of a lane on the compliant floor: the contact points' body force and torque,
        from the canonical state, added to the disturbance columns the rest of the derivative
        reads (rotorlab.dynamics.ground_contact)."""
        fx, fy, fz, mx, my, mz = _contact_wrench(lane_canonical(s), P, j)
        return _free_rates(s, t, u, P, add_body_wrench(d, fx, fy, fz, mx, my, mz), j)


@block_jit
def derivative(X, U, P, D, OUT):
    """dX/dt (NX, L) of a block of this shape into OUT: X (NX, L) states, U (4, L) rotor speed
    commands [rad/s], P (NP, L) parameters, D (ND, L) disturbances."""
    for j in range(X.shape[1]):
        s = state_of(X, j)
        put_state(OUT, j, lane_rates(s, lane_trig(s), speeds_of(U, j), P, dist_of(D, j), j))


@block_jit(inline=False)
def plant_step_direct(X, XN, OMEGA, P, D, h, WIDE):
    """The RK4 step of :func:`plant_step` for the lanes j with WIDE[j] != 0 (the others are
    left as they are), the trigonometry of every stage computed from its own angles
    (rotorlab.dynamics.trig.sincos): the step of a lane one of whose RK4 stages turns an
    Euler angle by more than SMALL_ANGLE_RAD (a rate of 1571 rad/s at 1 ms). It is the rare
    case: not inlined, and its stages a loop, one derivative in its code instead of four (a
    fresh cache compiled the demo's kernel in 23.8 s so, 28.2 s with the stages written out).
    The weighted sum accumulates in the tableau's order, as rk4_sum adds it."""
    for j in range(X.shape[1]):
        if WIDE[j] == 0:
            continue
        s = state_of(X, j)
        u = speeds_of(OMEGA, j)
        d = dist_of(D, j)
        k = lane_rates(s, lane_trig(s), u, P, d, j)
        acc = axpy(ZERO_STATE, k, 1.0 / 6.0)
        for stage in range(1, 4):
            x = axpy(s, k, h * (0.5 if stage < 3 else 1.0))
            k = lane_rates(x, lane_trig(x), u, P, d, j)
            acc = axpy(acc, k, 1.0 / 3.0 if stage < 3 else 1.0 / 6.0)
        put_state(XN, j, axpy(s, acc, h))


@block_jit
def plant_step(X, XN, OMEGA, P, D, h, WIDE):
    """XN (NX, L) = the block X (NX, L) one step of h [s] on, by the shape's integrator (RK4
    or explicit Euler), the rotor speed commands OMEGA (4, L) and disturbances D (ND, L)
    held. Each lane is loaded once and its stages stay in registers: the four derivatives
    of RK4 are one lane loop, summed in the textbook tableau's order (x + (h a) k for a
    stage, x + h (k1 / 6 + k2 / 3 + k3 / 3 + k4 / 6) for the step).

    A model with Euler angles gets the stages' trigonometry by angle addition from the
    step's start (rotorlab.dynamics.common.stage_trig: sin(a + d) from sin a, cos a and the
    stage's increment d = h a_i k); a lane with an increment above SMALL_ANGLE_RAD is marked
    in WIDE (L,) int64, a work array, and stepped again by :func:`plant_step_direct`. Each
    lane's step depends on that lane alone, so a batch flies as its vehicles one by one."""
    n_wide = 0
    for j in range(X.shape[1]):
        s = state_of(X, j)
        u = speeds_of(OMEGA, j)
        d = dist_of(D, j)
        t = lane_trig(s)
        k1 = lane_rates(s, t, u, P, d, j)
        if RK4:
            t2, w2 = lane_stage_trig(t, k1, h * 0.5)
            k2 = lane_rates(axpy(s, k1, h * 0.5), t2, u, P, d, j)
            t3, w3 = lane_stage_trig(t, k2, h * 0.5)
            k3 = lane_rates(axpy(s, k2, h * 0.5), t3, u, P, d, j)
            t4, w4 = lane_stage_trig(t, k3, h * 1.0)
            k4 = lane_rates(axpy(s, k3, h * 1.0), t4, u, P, d, j)
            put_state(XN, j, rk4_sum(s, k1, k2, k3, k4, h))
            if EULER_TRIG:
                wide = 1 if max(w2, max(w3, w4)) > SMALL_ANGLE_RAD else 0
                WIDE[j] = wide
                n_wide += wide
        else:
            put_state(XN, j, axpy(s, k1, h))
    if RK4 and EULER_TRIG and n_wide > 0:
        plant_step_direct(X, XN, OMEGA, P, D, h, WIDE)


@njit(cache=True, _nrt=False, inline="always")
def control_step(X, C, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT, OMEGA, THR, SAT):
    """One controller update of a block, the one shared by the kernel, the adaptive
    integrator and the closed-loop analysis: measure (C = canonical state of X), run the
    controller on the references REF, actuate (OMEGA rotor speed commands [rad/s], THR
    throttle [%], SAT flags) and set instantaneous motors (tau_m = 0) to their command.
    INTEG (NI, L) holds the controller state (loop integrators, values kept from the
    previous update); INTEG_NEW (NI, L) is a work array."""
    to_canonical(X, C)
    control_on(X, C, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT, OMEGA, THR, SAT)


@njit(cache=True, _nrt=False, inline="always")
def control_on(X, C, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT, OMEGA, THR, SAT):
    """The controller update of :func:`control_step` on the canonical state C it is given
    (the true state, or an estimator's view of it)."""
    copy(INTEG, INTEG_NEW)  # the controller state a controller leaves alone stays
    control_update(C, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT)
    copy(INTEG_NEW, INTEG)
    actuate(REQ, P, OMEGA, THR, SAT)
    for j in range(X.shape[1]):
        if P[P_TAU, j] <= 0.0:
            for m in range(4):
                X[S_ROTOR + m, j] = motor_state(OMEGA[m, j], P, j)


@njit(cache=True, _nrt=False)
def feedback_view(C, HOLD, E, EP, CE):
    """What the controller reads, CE (NC, L): the estimator's view where a lane flies on its
    estimate (EP[EP_FEEDBACK] = 1), else the true canonical state C."""
    estimator_view(C, HOLD, E, CE)
    for j in range(C.shape[1]):
        if EP[EP_FEEDBACK, j] == 0.0:
            for n in range(NC):
                CE[n, j] = C[n, j]


@njit(cache=True, _nrt=False)
def battery_draw(X, P, D, WB, BAT):
    """The battery of a block for its rotor speeds now (WB (4, L) a work array): current,
    voltages, status, and the speed ceiling of the next controller update
    (rotorlab.dynamics.battery.solve)."""
    for j in range(X.shape[1]):
        for m in range(4):
            WB[m, j] = motor_speed(X[S_ROTOR + m, j], P, j)
    battery_solve(WB, P, D, BAT)


@njit(cache=True, _nrt=False, inline="always")
def record_row(out, lo, L, row, X, C, P, D, OMEGA, THR, REQ, ATT, SAT, alive):
    """Output row ``row`` of every live lane: canonical state, rotor speeds, the wrench
    they give (A [(1 - l_i) Omega_i^2], with the faults' thrust losses l_i of this step's
    disturbance columns D, U1..U3 times the ground-effect gain), the controller's latest
    commands and saturation flags."""
    to_canonical(X, C)
    for j in range(L):
        if not alive[j]:
            continue
        i = lo + j
        for n in range(NC):
            out.state[i, row, n] = C[n, j]
        ge = ground_gain(X[S_POS + 2, j], P, j) if AERODYNAMIC else 1.0
        for k in range(4):
            u = 0.0
            for m in range(4):
                om = motor_speed(X[S_ROTOR + m, j], P, j)
                u += P[P_MIX + 4 * k + m, j] * (om * om * (1.0 - D[D_ROTOR_LOSS + m, j]))
            out.wrench[i, row, k] = u * ge if k < 3 else u
            out.rotor[i, row, k] = motor_speed(X[S_ROTOR + k, j], P, j)
            out.rotor_cmd[i, row, k] = OMEGA[k, j]
            out.throttle[i, row, k] = THR[k, j]
            out.request[i, row, k] = REQ[k, j]
            out.att_ref[i, row, k] = ATT[k, j]
            out.saturated[i, row, k] = SAT[k, j]
        out.n_rec[i] = row + 1


@njit(cache=True, _nrt=False)
def keep_end(out, lo, L, X, INTEG, SB, HOLD, E):
    """The state X (NX, L) and controller state INTEG (NI, L) where the flight ends, into
    out.x_end and out.integ_end (rows lo .. lo + L); the sensors' and the estimator's rows
    SB, HOLD, E into out.sb_end, hold_end, e_end where those are kept."""
    for j in range(L):
        for n in range(NX):
            out.x_end[lo + j, n] = X[n, j]
        for n in range(NI):
            out.integ_end[lo + j, n] = INTEG[n, j]
    if out.sb_end.shape[0] > 0:
        for j in range(L):
            for n in range(NB_S):
                out.sb_end[lo + j, n] = SB[n, j]
            for n in range(NH_S):
                out.hold_end[lo + j, n] = HOLD[n, j]
            for n in range(NE_E):
                out.e_end[lo + j, n] = E[n, j]


@njit(cache=True)
def block_arrays(L):
    """The work arrays of a block of L lanes (uninitialised; fly_block sets what it reads):
    state, parameters, gains, the next state, canonical state, references, disturbance,
    controller state, commands, flags, the sensors', the estimator's and the battery's rows, the
    plant step's flags (its ``WIDE``). A batch
    allocates them once and reuses them block after block (a flight of a few steps, an
    environment step, would otherwise spend its time allocating)."""
    return (
        np.empty((NX, L)), np.zeros((NP, L)), np.empty((NG, L)), np.empty((NX, L)), np.empty((NC, L)),
        np.empty((NR, L)),
        np.empty((ND, L)), np.empty((NI, L)), np.empty((NI, L)), np.empty((4, L)), np.empty((4, L)),
        np.empty((4, L)), np.empty((4, L)), np.empty((4, L), dtype=np.uint8), np.empty(L, dtype=np.int64),
        np.empty(L, dtype=np.bool_), np.empty((NSP_S, L)), np.empty((NB_S, L)),
        np.empty((NK_S, L), dtype=np.uint64), np.empty((NH_S, L)), np.empty((NE_E, L)), np.empty((NEP_E, L)),
        np.empty((NC if ESTIMATED else 0, L)), np.empty((4 if BATTERED else 0, L)), np.empty((NB_B, L)),
        np.zeros(L, dtype=np.int64),
    )  # fmt: skip


@njit(cache=True)
def fly_block(b, x0, integ0, params, gains, refs, dist, dt, n_steps, ctrl_every, record_every, out, stop,
              sens, work):  # fmt: skip
    """Fly block b (vehicles b LANES .. ) of the batch on the work arrays ``work``
    (:func:`block_arrays` of its lanes); see :func:`run`."""
    N = x0.shape[0]
    lo = b * LANES
    L = min(LANES, N - lo)
    (X, P, G, XT, C, REF, D, INTEG, INTEG_NEW, OMEGA, THR, REQ, ATT, SAT, ST, alive, SP, SB,
     KEY, HOLD, E, EP, CE, WB, BAT, WIDE) = work  # fmt: skip
    for j in range(L):
        i = lo + j
        for n in range(NX):
            X[n, j] = x0[i, n]
        for n in range(NP_SHAPE):
            P[n, j] = params[i, n]
        gi = i if gains.shape[0] > 1 else 0
        for n in range(NG):
            G[n, j] = gains[gi, n]
        ci = i if integ0.shape[0] > 1 else 0
        for n in range(NI):
            INTEG[n, j] = integ0[ci, n]
    D[:] = 0.0
    INTEG_NEW[:] = 0.0
    OMEGA[:] = 0.0
    THR[:] = np.nan
    REQ[:] = 0.0
    ATT[:] = np.nan
    SAT[:] = 0
    ST[:] = 0
    alive[:] = True
    SB[:] = 0.0
    KEY[:] = 0
    HOLD[:] = np.nan
    E[:] = 0.0
    EP[:] = 0.0
    if SENSED:
        to_canonical(X, C)
        sensors_start(lo, L, sens, C, SP, SB, KEY, HOLD)
    if ESTIMATED:
        for j in range(L):
            ei = lo + j if sens.est.shape[0] > 1 else 0
            for n in range(NEP_E):
                EP[n, j] = sens.est[ei, n]
        estimator_start(lo, L, C, SP, EP, E)
    if SENSED and sens.sb0.shape[0] > 0:  # a flight that goes on: the rows where the last one ended
        for j in range(L):
            for n in range(NB_S):
                SB[n, j] = sens.sb0[lo + j, n]
            for n in range(NH_S):
                HOLD[n, j] = sens.hold0[lo + j, n]
            for n in range(NE_E):
                E[n, j] = sens.e0[lo + j, n]
    fly_lanes(lo, L, x0, refs, dist, dt, n_steps, ctrl_every, record_every, out, stop, sens,
              X, P, G, XT, C, REF, D, INTEG, INTEG_NEW, OMEGA, THR, REQ, ATT, SAT, ST,
              alive, SP, SB, KEY, HOLD, E, EP, CE, WB, BAT, WIDE)


@njit(cache=True, _nrt=False)
def fly_lanes(lo, L, x0, refs, dist, dt, n_steps, ctrl_every, record_every, out, stop, sens,
              X, P, G, XT, C, REF, D, INTEG, INTEG_NEW, OMEGA, THR, REQ, ATT, SAT, ST,
              alive, SP, SB, KEY, HOLD, E, EP, CE, WB, BAT, WIDE):
    """The flight loop of a block (its work arrays allocated by fly_block)."""
    n_alive = L
    fed = False  # whether a lane flies on its estimate (else the estimator only watches)
    if ESTIMATED:
        for j in range(L):
            if EP[EP_FEEDBACK, j] != 0.0:
                fed = True
    for j in range(L):
        out.status[lo + j] = STATUS_OK
        out.stop_step[lo + j] = n_steps
        out.n_rec[lo + j] = 0
    n_ref = refs.shape[1]
    n_dist = dist.shape[1]
    if n_dist == 1:
        for j in range(L):
            di = lo + j if dist.shape[0] > 1 else 0
            for n in range(ND):
                D[n, j] = dist[di, 0, n]
    if BATTERED:  # the start's voltage sets the ceiling of the first update
        battery_start(P, dt, BAT)
        battery_draw(X, P, D, WB, BAT)
    dt_ctrl = dt * ctrl_every
    recording = out.state.shape[1] > 0  # outputs without rows: a flight kept for its end only
    for step in range(n_steps + 1):
        if step % STOP_CHECK_STEPS == 0 and stop[0] != 0:
            for j in range(L):
                if alive[j]:
                    out.status[lo + j] = STATUS_INTERRUPTED
                    out.stop_step[lo + j] = step
            keep_end(out, lo, L, X, INTEG, SB, HOLD, E)
            break
        if step == n_steps:  # before the last update: a flight that goes on starts from here
            keep_end(out, lo, L, X, INTEG, SB, HOLD, E)
        clock = step + sens.step0[0]  # the sensors' clock: plant steps since their start
        if SENSED and sensors_due(clock, sens.every, sens.delay):
            to_canonical(X, C)
            sensors_sample(clock, C, P, SP, SB, KEY, sens.every, sens.delay, HOLD)
        if ESTIMATED:
            estimator_update(clock, dt, sens.every, sens.delay, HOLD, SP, P, EP, E)
        if n_dist > 1:  # this step's disturbances (the recorded wrench reads the rotor faults)
            s = min(step, n_dist - 1)
            for j in range(L):
                di = lo + j if dist.shape[0] > 1 else 0
                for n in range(ND):
                    D[n, j] = dist[di, s, n]
        if step % ctrl_every == 0:
            k = min(step // ctrl_every, n_ref - 1)
            for j in range(L):
                ri = lo + j if refs.shape[0] > 1 else 0
                for n in range(NR):
                    REF[n, j] = refs[ri, k, n]
            if ESTIMATED and fed:
                to_canonical(X, C)
                feedback_view(C, HOLD, E, EP, CE)
                control_on(X, CE, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT, OMEGA, THR, SAT)
            else:
                control_step(X, C, REF, G, INTEG, INTEG_NEW, P, dt_ctrl, REQ, ATT, OMEGA, THR, SAT)
        if BATTERED:  # the current of this step's rotor speeds, held over the step
            battery_draw(X, P, D, WB, BAT)
        if recording and step % record_every == 0:
            record_row(out, lo, L, step // record_every, X, C, P, D, OMEGA, THR, REQ, ATT, SAT, alive)
            if SENSED:
                record_sensors(out, lo, L, step // record_every, HOLD, alive)
            if ESTIMATED:
                record_estimate(out, lo, L, step // record_every, C, SP, SB, EP, E, alive)
            if BATTERED:
                record_battery(out, lo, L, step // record_every, BAT, alive)
        if BATTERED:  # an empty or overloaded battery ends the flight (its row recorded)
            for j in range(L):
                if alive[j] and BAT[BS_STATUS, j] != STATUS_OK:
                    alive[j] = False
                    n_alive -= 1
                    out.status[lo + j] = int(BAT[BS_STATUS, j])
                    out.stop_step[lo + j] = step
                    for n in range(NX):
                        X[n, j] = x0[lo + j, n]
                    for n in range(NI):
                        INTEG[n, j] = 0.0
                    battery_reset(P, BAT, j)
            if n_alive == 0:
                break
        if step == n_steps:
            break
        plant_step(X, XT, OMEGA, P, D, dt, WIDE)
        X, XT = XT, X  # the next state; the last one's array is the next step's work array
        if BATTERED:
            battery_advance(P, BAT, dt)
        project(X, P)
        state_status(X, ST)
        for j in range(L):
            if alive[j] and ST[j] != STATUS_OK:
                alive[j] = False
                n_alive -= 1
                out.status[lo + j] = ST[j]
                out.stop_step[lo + j] = step + 1
                # the stopped lane flies on, unrecorded, from its start (finite numbers
                # instead of whatever made it stop)
                for n in range(NX):
                    X[n, j] = x0[lo + j, n]
                for n in range(NI):
                    INTEG[n, j] = 0.0
                if BATTERED:
                    battery_reset(P, BAT, j)
        if n_alive == 0:
            break


@njit(cache=True, nogil=True)
def run(x0, integ0, params, gains, refs, dist, dt, n_steps, ctrl_every, record_every, out, stop, sens):
    """Fly a batch of N vehicles, block after block of LANES, on the calling thread (it
    releases the GIL: rotorlab.sim.threads flies slices of a batch on several threads).

    x0 (N, NX) initial states; integ0 (N or 1, NI) initial controller states (zeros for a
    new flight; a flight that goes on passes the integ_end of the last); params (N, NP);
    gains (N or 1, NG); refs (N or 1, K, NR) references at the controller updates;
    dist (N or 1, T, ND) disturbances per plant step (T = 1: constant); dt [s]; n_steps
    plant steps; ctrl_every plant steps per controller update; record_every plant steps
    per output row. ``out``
    (rotorlab.sim.outputs.Outputs) is written in place. ``stop`` (1,) int64: set it non-zero
    (from another thread) and every vehicle still flying stops within STOP_CHECK_STEPS
    steps with status STATUS_INTERRUPTED, its rows so far kept. ``sens``
    (rotorlab.sim.outputs.SensorInputs): the sensors' parameters, seeds, periods and latencies (unread
    by a sensor-free shape).
    """
    n = x0.shape[0]
    full = block_arrays(LANES if n >= LANES else n)  # reused by every full block
    for b in range((n + LANES - 1) // LANES):
        lanes = min(LANES, n - b * LANES)
        work = full if lanes == full[0].shape[1] else block_arrays(lanes)
        fly_block(b, x0, integ0, params, gains, refs, dist, dt, n_steps, ctrl_every, record_every, out, stop,
                  sens, work)  # fmt: skip
