"""The peer simulators of benchmarks/bench_batch.py: RotorPy (loop and batched), crazyflow,
and a plain hand-written numba loop of the same flight (benchmarks/plain_numba.py).

Neither RotorPy nor crazyflow takes rotorlab's controller, so each flies the hover-and-step
references through its own attitude loop and motor model with a PD altitude loop written
here; the plain numba loop flies rotorlab's own flight.
"""

from __future__ import annotations

import importlib.util
import math
import time
from typing import Any

from batch_common import (
    DT_S,
    PEER_KD_Z,
    PEER_KP_Z,
    ROLL_STEP_DEG,
    STEP_TIME_S,
    Z0_M,
    Z_STEP_M,
    Flight,
    Simulator,
)

# ----------------------------------------------------------------- peers


def _peer_refs(t: float) -> tuple[float, float]:
    """(z_ref [m], roll_ref [rad]) of the case at time t."""
    on = t >= STEP_TIME_S - 1e-12
    return (Z0_M + Z_STEP_M if on else Z0_M), (math.radians(ROLL_STEP_DEG) if on else 0.0)


def _quadsim_rotorpy_params() -> dict[str, Any]:
    """quadsim-plus as a RotorPy parameter dict (no aerodynamics)."""
    import numpy as np

    from rotorlab.vehicle.build import load_vehicle

    v = load_vehicle("quadsim-plus")
    inertia = v.inertia_kg_m2
    return {
        "mass": v.mass_kg,
        "Ixx": inertia[0, 0], "Iyy": inertia[1, 1], "Izz": inertia[2, 2],
        "Ixy": inertia[0, 1], "Ixz": inertia[0, 2], "Iyz": inertia[1, 2],
        "num_rotors": 4,
        "rotor_pos": {f"r{i + 1}": np.array(v.rotor_positions_b[i], dtype=float) for i in range(4)},
        # RotorPy's rotor_directions multiply the reaction torque: -1 for a CCW rotor
        "rotor_directions": -np.asarray(v.rotor_spin, dtype=float),
        "rI": np.zeros(3),
        "c_Dx": 0.0, "c_Dy": 0.0, "c_Dz": 0.0,
        "k_eta": v.thrust_coeff, "k_m": v.torque_coeff,
        "k_d": 0.0, "k_z": 0.0, "k_h": 0.0, "k_flap": 0.0,
        "tau_m": v.motor_time_constant_s,
        "rotor_speed_min": v.min_speed_rad_s, "rotor_speed_max": v.max_speed_rad_s,
        "motor_noise_std": 0.0,
        "hover_speed": v.hover_speed_rad_s, "gravity": v.gravity_m_s2,
    }  # fmt: skip


def rotorpy_simulator(n_steps: int) -> Simulator:
    """RotorPy's Multirotor, one Python object per vehicle, stepped in a Python loop."""
    import numpy as np
    from rotorpy.vehicles.multirotor import Multirotor
    from scipy.spatial.transform import Rotation

    params = _quadsim_rotorpy_params()
    mass, g, hover = params["mass"], params["gravity"], params["hover_speed"]
    q_level = np.array([0.0, 0.0, 0.0, 1.0])
    q_roll = Rotation.from_euler("x", ROLL_STEP_DEG, degrees=True).as_quat()

    def initial() -> dict[str, np.ndarray]:
        return {
            "x": np.array([0.0, 0.0, Z0_M]), "v": np.zeros(3), "q": q_level.copy(),
            "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, hover),
        }  # fmt: skip

    def build(n: int) -> Flight:
        quads = [
            Multirotor(
                params, initial_state=initial(), control_abstraction="cmd_ctatt", aero=False,
                integrator_kwargs={"method": "RK45", "first_step": DT_S},
            )
            for _ in range(n)
        ]  # fmt: skip

        def run(steps: int) -> list[dict[str, np.ndarray]]:
            states = [initial() for _ in range(n)]
            for k in range(steps):
                z_ref, roll = _peer_refs(k * DT_S)
                q_cmd = q_roll if roll else q_level
                for i, quad in enumerate(quads):
                    s = states[i]
                    thrust = mass * (g + PEER_KP_Z * (z_ref - s["x"][2]) - PEER_KD_Z * s["v"][2])
                    states[i] = quad.step(s, {"cmd_thrust": thrust / math.cos(roll), "cmd_q": q_cmd}, DT_S)
            return states

        def summary(states: list[dict[str, np.ndarray]]) -> tuple[float, float, int]:
            s = states[0]
            roll = Rotation.from_quat(s["q"]).as_euler("xyz", degrees=True)[0]
            ok = sum(bool(np.all(np.isfinite(st["x"]))) for st in states)
            return float(s["x"][2]), float(roll), ok

        return Flight(run=run, summary=summary)

    what = (
        "rotorpy.vehicles.Multirotor with quadsim-plus's numbers (no aero), motor lag, "
        "RotorPy's own cmd_ctatt attitude loop + PD altitude loop here, scipy solve_ivp RK45 "
        "(first_step = 1 ms) per 1 ms step, one Python object per vehicle, float64"
    )
    return Simulator("rotorpy", what, build, linear=True)


def rotorpy_batched_simulator(n_steps: int) -> Simulator:
    """RotorPy's BatchedMultirotor (torch), all N vehicles in one tensor."""
    import torch
    from rotorpy.vehicles.multirotor import BatchedMultirotor, BatchedMultirotorParams
    from scipy.spatial.transform import Rotation

    params = _quadsim_rotorpy_params()
    mass, g, hover = params["mass"], params["gravity"], params["hover_speed"]
    dev = torch.device("cpu")
    q_roll_np = Rotation.from_euler("x", ROLL_STEP_DEG, degrees=True).as_quat()

    def build(n: int) -> Flight:
        bparams = BatchedMultirotorParams([params] * n, n, dev)

        def initial() -> dict[str, torch.Tensor]:
            x = torch.zeros(n, 3, dtype=torch.double)
            x[:, 2] = Z0_M
            q = torch.zeros(n, 4, dtype=torch.double)
            q[:, 3] = 1.0
            return {
                "x": x, "v": torch.zeros(n, 3, dtype=torch.double), "q": q,
                "w": torch.zeros(n, 3, dtype=torch.double), "wind": torch.zeros(n, 3, dtype=torch.double),
                "rotor_speeds": torch.full((n, 4), hover, dtype=torch.double),
            }  # fmt: skip

        quad = BatchedMultirotor(
            bparams, n, initial(), dev, control_abstraction="cmd_ctatt", aero=False, integrator="rk4"
        )
        idxs = torch.arange(n)
        q_level = torch.tensor([0.0, 0.0, 0.0, 1.0], dtype=torch.double).repeat(n, 1)
        q_roll = torch.tensor(q_roll_np, dtype=torch.double).repeat(n, 1)

        def run(steps: int) -> dict[str, torch.Tensor]:
            s = initial()
            with torch.no_grad():
                for k in range(steps):
                    z_ref, roll = _peer_refs(k * DT_S)
                    acc = g + PEER_KP_Z * (z_ref - s["x"][:, 2]) - PEER_KD_Z * s["v"][:, 2]
                    thrust = (mass / math.cos(roll)) * acc
                    control = {"cmd_thrust": thrust.unsqueeze(-1), "cmd_q": q_roll if roll else q_level}
                    s = quad.step(s, control, DT_S, idxs)
            return s

        def summary(s: dict[str, torch.Tensor]) -> tuple[float, float, int]:
            roll = Rotation.from_quat(s["q"][0].numpy()).as_euler("xyz", degrees=True)[0]
            ok = int(torch.isfinite(s["x"]).all(dim=1).sum())
            return float(s["x"][0, 2]), float(roll), ok

        return Flight(run=run, summary=summary)

    what = (
        "rotorpy.vehicles.BatchedMultirotor (torch, CPU) with quadsim-plus's numbers (no aero), "
        "motor lag, RotorPy's own cmd_ctatt attitude loop + PD altitude loop here, torchdiffeq "
        "RK4 at 1 kHz, float64"
    )
    return Simulator("rotorpy-batched", what, build)


def crazyflow_simulator(n_steps: int) -> Simulator:
    """crazyflow's Sim (JAX, CPU), N worlds of one drone, the whole flight in one jit call."""
    import warnings

    import jax
    import jax.numpy as jnp
    import mujoco
    import numpy as np
    from crazyflow import Control, Drone, Dynamics, Sim
    from crazyflow.dynamics import load_params
    from crazyflow.sim.integration import Integrator
    from crazyflow.sim.pipeline import insert_fn_before
    from scipy.spatial.transform import Rotation

    freq = int(round(1.0 / DT_S))
    g = 9.81
    roll_rad = math.radians(ROLL_STEP_DEG)
    drone = Drone.cf21B_500

    def build(n: int) -> Flight:
        # MuJoCo warns that the drone spec is attached with an empty prefix and would log that
        # to MUJOCO_LOG.TXT in the working directory: silenced while the scene is built
        previous = mujoco.get_mju_user_warning()
        try:
            mujoco.set_mju_user_warning(lambda _msg: None)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                sim = Sim(
                    n_worlds=n, n_drones=1, drone=drone, dynamics=Dynamics.first_principles,
                    control=Control.attitude, integrator=Integrator.rk4, freq=freq, attitude_freq=freq,
                    force_torque_freq=freq, device="cpu",
                )  # fmt: skip
        finally:
            mujoco.set_mju_user_warning(previous)
        p = load_params(Dynamics.first_principles, sim.drone)
        mass = float(p["mass"])
        c0, c1, c2 = (float(c) for c in p["rpm2thrust"])  # thrust per rotor [N] = c0 + c1 rpm + c2 rpm^2
        per_rotor = mass * g / 4.0
        hover_rpm = (-c1 + math.sqrt(c1 * c1 - 4.0 * c2 * (c0 - per_rotor))) / (2.0 * c2)

        def hover_and_step(data):
            """Attitude setpoint [roll, pitch, yaw, thrust N] of the case, before their controller."""
            t = data.core.steps[..., 0] / data.core.freq
            on = (t >= STEP_TIME_S - 1e-9)[:, None]
            z, vz = data.states.pos[..., 2], data.states.vel[..., 2]
            z_ref = jnp.where(on, Z0_M + Z_STEP_M, Z0_M)
            roll = jnp.where(on, roll_rad, 0.0)
            thrust = mass * (g + PEER_KP_Z * (z_ref - z) - PEER_KD_Z * vz) / jnp.cos(roll)
            zero = jnp.zeros_like(z)
            att = data.controls.attitude
            cmd = jnp.stack([roll, zero, zero, thrust], axis=-1).astype(att.staged_cmd.dtype)
            return data.replace(controls=data.controls.replace(attitude=att.replace(staged_cmd=cmd)))

        insert_fn_before(sim.step_pipeline, "attitude_controller", hover_and_step, name="hover_and_step")
        sim.build_step_fn()
        st = sim.default_data.states
        st = st.replace(pos=st.pos.at[..., 2].set(Z0_M), rotor_vel=jnp.full_like(st.rotor_vel, hover_rpm))
        sim.default_data = sim.default_data.replace(states=st)

        def reset() -> None:
            sim.reset()
            jax.block_until_ready(sim.data)

        def run(steps: int):
            sim.step(steps)  # jitted with a static step count: the first call per count compiles
            jax.block_until_ready(sim.data)
            return sim.data.states

        def probe(k: int) -> float:
            reset()
            run(k)
            reset()
            t1 = time.perf_counter()
            run(k)
            return time.perf_counter() - t1

        def warm() -> None:
            reset()
            run(n_steps)

        def summary(states) -> tuple[float, float, int]:
            pos = np.asarray(states.pos)
            roll = Rotation.from_quat(np.asarray(states.quat[0, 0], dtype=float)).as_euler("xyz")[0]
            ok = int(np.isfinite(pos).all(axis=(1, 2)).sum())
            return float(pos[0, 0, 2]), math.degrees(roll), ok

        return Flight(run=run, summary=summary, reset=reset, warm=warm, probe=probe)

    x64 = "float64" if jax.config.jax_enable_x64 else "float32"
    what = (
        f"crazyflow Sim, its own drone ({drone}) and model (first_principles, rotor dynamics), "
        "its Mellinger attitude loop at 1 kHz + PD altitude loop here as a pipeline stage, "
        f"RK4 at 1 kHz, whole flight in one jitted scan, JAX on CPU, {x64}"
    )
    return Simulator("crazyflow", what, build)


def plain_numba_simulator(n_steps: int) -> Simulator:
    """benchmarks/plain_numba.py's loop; imported here, not at the top, because importing numba
    imports scipy, and crazyflow must be imported before scipy is."""
    from plain_numba import plain_numba_simulator as build

    return build(n_steps)


PEER_BUILDERS = {
    "plain-numba": (("numba",), plain_numba_simulator),
    "rotorpy": (("rotorpy",), rotorpy_simulator),
    "rotorpy-batched": (("rotorpy", "torch", "torchdiffeq", "roma"), rotorpy_batched_simulator),
    "crazyflow": (("crazyflow", "jax"), crazyflow_simulator),
}


def _missing(modules: tuple[str, ...]) -> list[str]:
    return [m for m in modules if importlib.util.find_spec(m) is None]


def _version(module: str) -> str:
    try:
        from importlib.metadata import version

        return version(module)
    except Exception:  # noqa: BLE001 - a version is only printed
        return "?"
