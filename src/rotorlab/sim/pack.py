"""A scenario into the kernel's arrays and the kernel's outputs back into a Result.

:func:`prepare` samples a scenario's signals and packs its vehicle
(:func:`rotorlab.params.vehicle_params`), gains, references and disturbances into a
:class:`Prepared` row; :func:`result_from_outputs` turns one row of the kernel's outputs
into a :class:`~rotorlab.output.result.Result`. The fixed-step kernel
(:mod:`rotorlab.sim.simulate`), the adaptive integrator (:mod:`rotorlab.sim.adaptive`),
batches and the closed-loop analysis all pack and unpack through here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.coordinates import from_canonical
from ..dynamics.registry import model_entry, motor_entry
from ..layout import (
    BATTERY_OUTPUTS,
    D_ROTOR_LOSS,
    D_WIND_W,
    ND,
    NR,
    R_ACC,
    R_ALT,
    R_RATE,
    R_VEL,
    R_X,
    R_Y,
    R_YAW,
    STATUS_BATTERY_EMPTY,
    STATUS_BATTERY_OVERLOAD,
    STATUS_DIVERGED,
    STATUS_INTERRUPTED,
    STATUS_NAMES,
    STATUS_OK,
    STATUS_SINGULAR,
)
from ..output.crash import first_impact
from ..output.result import Result
from ..params import vehicle_params
from ..scenario.build import Scenario
from ..scenario.estimator import estimate_columns
from ..scenario.faults import rotor_losses
from ..scenario.signals import sample_channel_rates, sample_channels
from .memory import zeros_large
from .outputs import Outputs

#: the result.csv column of each battery output (rotorlab.layout.BATTERY_OUTPUTS): state of charge,
#: terminal voltage [V], current [A], electrical power [W], energy drawn [J], open-circuit voltage [V],
#: the RC pair's voltage [V]
BATTERY_COLUMNS = {"BO_SOC": "soc", "BO_V": "battery_v", "BO_I": "battery_a", "BO_POWER": "battery_w",
                   "BO_ENERGY": "battery_j", "BO_OCV": "battery_ocv_v", "BO_V1": "battery_rc_v"}  # fmt: skip


@dataclass(frozen=True, eq=False)
class Prepared:
    """The kernel's inputs for one scenario: x0 (NX,), params (NP,), gains (NG,),
    refs (K, NR) at the controller updates, dist (T, ND) per plant step (T = 1: constant);
    with sensors, sensor_params (NSP,) (rotorlab.layout.SENSOR_PARAMS) and the noise seed; with an
    estimator, est_params (NEP,) (rotorlab.layout.EST_PARAMS)."""

    x0: np.ndarray
    params: np.ndarray
    gains: np.ndarray
    refs: np.ndarray
    dist: np.ndarray
    sensor_params: np.ndarray | None = None
    seed: int = 0
    est_params: np.ndarray | None = None


def control_times(scenario: Scenario) -> np.ndarray:
    """Times [s] of the controller updates, (K,)."""
    n_ctrl = scenario.n_steps // scenario.ctrl_every + 1
    return np.arange(n_ctrl) * scenario.control_period_s


def reference_channels(scenario: Scenario, t: np.ndarray) -> np.ndarray:
    """The references (K, NR) at times t: four channels, velocity and acceleration
    feed-forward (world axes; zero unless a trajectory gives them), the channels' time
    derivatives (from the trajectory, or as the file gives them, or each command signal's
    own derivative)."""
    refs = zeros_large((len(t), NR))
    if scenario.trajectory is not None:
        traj = scenario.trajectory.sample(t)
        refs[:, R_X] = traj.pos_w[:, 0]
        refs[:, R_Y] = traj.pos_w[:, 1]
        refs[:, R_YAW] = traj.yaw
        refs[:, R_ALT] = traj.pos_w[:, 2]
        refs[:, R_VEL : R_VEL + 3] = traj.vel_w
        refs[:, R_ACC : R_ACC + 3] = traj.acc_w
        refs[:, R_RATE] = traj.vel_w[:, 0]
        refs[:, R_RATE + 1] = traj.vel_w[:, 1]
        refs[:, R_RATE + 2] = traj.yaw_rate
        refs[:, R_RATE + 3] = traj.vel_w[:, 2]
    else:  # written straight into the (zero) array
        commands = list(scenario.commands)
        sample_channels(commands, t, out=refs[:, :4])
        sample_channel_rates(commands, t, out=refs[:, R_RATE : R_RATE + 4])
        for k, rate in enumerate(scenario.command_rates):
            if rate is not None:
                refs[:, R_RATE + k] = rate.sample(t)
    return refs


def model_state(model: str, c: np.ndarray, rotor_speeds: np.ndarray, motor: str = "speed-lag",
                thrust_coeff: float = 1.0) -> np.ndarray:  # fmt: skip
    """The state row (NX,) of model ``model`` from a canonical state (12,) and rotor
    speeds (4,) [rad/s] (complex in, complex out); the motor slots hold what the motor
    form ``motor`` keeps there (rotor speeds, or thrusts C_T Omega^2 with thrust_coeff C_T
    [N/(rad/s)^2])."""
    e = model_entry(model)
    return from_canonical(
        c, motor_entry(motor).state_of_speed(rotor_speeds, thrust_coeff), quaternion=e.quaternion,
        world_velocity=e.world_velocity, euler_rates=e.euler_rates,
    )  # fmt: skip


def prepare(scenario: Scenario) -> Prepared:
    """Sample the scenario's signals and pack its parameters for the kernel."""
    v = scenario.vehicle
    x0 = model_state(scenario.model, scenario.x0, scenario.rotor0_rad_s, v.motor_form, v.thrust_coeff)
    params = vehicle_params(
        scenario.vehicle, drag=scenario.drag, gyroscopic=scenario.gyroscopic, ground=scenario.ground,
        desaturation=scenario.desaturation, ground_effect=scenario.ground_effect, aero_terms=scenario.aero,
        contact=scenario.contact.params if scenario.contact is not None else None,
        battery=scenario.battery,
    )  # fmt: skip
    refs = reference_channels(scenario, control_times(scenario))
    if scenario.dist_per_step:
        t_steps = np.arange(scenario.n_steps + 1) * scenario.dt_s
        dist = zeros_large((len(t_steps), ND))
        dist[:, :D_WIND_W] = sample_channels(list(scenario.disturbance), t_steps)
        if scenario.wind is not None:
            dist[:, D_WIND_W : D_WIND_W + 3] = scenario.wind.sample(t_steps)
        if scenario.faults:
            dist[:, D_ROTOR_LOSS : D_ROTOR_LOSS + 4] = rotor_losses(scenario.faults, t_steps)
    else:
        dist = np.zeros((1, ND))
    sens = scenario.sensors
    if sens is None:
        return Prepared(x0, params, scenario.gains.copy(), refs, dist)
    est = scenario.estimator.params.copy() if scenario.estimator is not None else None
    return Prepared(x0, params, scenario.gains.copy(), refs, dist, sens.params.copy(), sens.seed, est)


def result_from_outputs(scenario: Scenario, out: Outputs, i: int, refs: np.ndarray | None = None) -> Result:
    """The Result of row ``i`` of a batch output, truncated where that vehicle stopped; ``refs``
    (K, NR): the references it flew at the controller updates (its Prepared.refs), else they
    are sampled again."""
    n = int(out.n_rec[i])
    t = np.arange(n) * scenario.dt_s * scenario.record_every
    status = int(out.status[i])
    message = ""
    if status != STATUS_OK:
        t_stop = int(out.stop_step[i]) * scenario.dt_s
        message = (
            f"stopped at t = {t_stop:.4g} s: "
            + {STATUS_DIVERGED: "the state became non-finite (the simulation diverged)",
               STATUS_SINGULAR: "pitch reached +-90 deg, where the Euler-angle model is singular "
                                "(use model = 'quaternion')",
               STATUS_INTERRUPTED: "interrupted",
               STATUS_BATTERY_EMPTY: "the battery's state of charge reached 0",
               STATUS_BATTERY_OVERLOAD: "the motors asked more power than the battery can give "
                                        "((OCV - V1)^2 / (4 R0))"}[status]
        )  # fmt: skip
    names = scenario.command_names
    # the references as the controller held them (zero-order hold between its updates)
    steps = np.arange(n) * scenario.record_every
    k = steps // scenario.ctrl_every
    if refs is None:
        refs = reference_channels(scenario, k * scenario.control_period_s)
    else:
        every, rest = divmod(scenario.record_every, scenario.ctrl_every)
        rows = refs[::every][:n] if rest == 0 else refs[k]  # a row on each update, or a gather
        refs = np.array(rows[:, : len(names)], order="F")  # the command channels, each contiguous
    # a batch of one hands over its arrays; rows of a larger batch are copied out so
    # that a Result never keeps the whole batch alive
    own = out.state.shape[0] > 1

    def take(key: str) -> np.ndarray:
        view = getattr(out, key)[i, :n]
        return view.copy() if own else view

    uses_throttle = n > 0 and not np.isnan(out.throttle[i, 0, 0])
    state = take("state")
    name = STATUS_NAMES[status]
    contact = scenario.contact
    hit = None
    if status == STATUS_OK:
        hit = first_impact(t, state, scenario.ground or contact is not None,
                           contact.points_b if contact is not None else None)  # fmt: skip
    if hit is not None:
        name = "crashed"
        message = f"crashed at t = {hit.t_s:.4g} s: hit the ground at {hit.speed_m_s:.3g} m/s"
    sensors = None
    if scenario.sensors is not None:
        sensors = {name: take("sensors")[:, row] for name, row in scenario.sensors.columns}
    estimate = None
    if scenario.estimator is not None:
        columns = estimate_columns(scenario.estimator.type)
        estimate = {name: take("estimate")[:, row] for name, row in columns}
    battery = None
    if scenario.battery:
        rows = take("battery")
        battery = {BATTERY_COLUMNS[name]: rows[:, offset] for name, offset, _ in BATTERY_OUTPUTS.fields}
    return Result(
        scenario=scenario,
        t=t,
        state=state,
        rotor_speed=take("rotor"),
        rotor_cmd=take("rotor_cmd"),
        throttle=take("throttle") if uses_throttle else None,
        request=take("request"),
        inner_ref=take("att_ref"),
        wrench=take("wrench"),
        saturated=out.saturated[i, :n].astype(bool),
        commands={f"{nm}": refs[:, j] for j, nm in enumerate(names)},
        status=name,
        message=message,
        sensors=sensors,
        estimate=estimate,
        battery=battery,
    )
