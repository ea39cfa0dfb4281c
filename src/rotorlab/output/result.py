"""The flight of one vehicle: named arrays with documented shapes and units.

A Result is data only. Files are written by :mod:`rotorlab.output.io`
(``write_result_csv``, ``write_canal16``) and plots drawn by :mod:`rotorlab.output.plots`
(``plot_result``); they take a Result, and nothing here imports them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import units
from ..rotation import euler_rate_matrix, euler_rotation_entries

if TYPE_CHECKING:
    from ..scenario.build import Scenario

STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


@dataclass(frozen=True, eq=False)
class Result:
    """One flight, R output rows at ``t``.

    t (R,) [s]; state (R, 12) canonical x y z [m] phi theta psi [rad] u v w [m/s, body]
    p q r [rad/s, body]; rotor_speed, rotor_cmd (R, 4) [rad/s]; throttle (R, 4) [%] or
    None when no throttle chain was used; request (R, 4) the motor-stage command before
    saturation (% throttle, rad/s, or U1 [N] U2..U4 [N m]); inner_ref (R, 4) the
    references the attitude/altitude loops tracked (phi*, theta*, psi* [rad], z* [m];
    NaN without a loop); wrench (R, 4) U1 [N], U2..U4 [N m] from the rotor speeds;
    saturated (R, 4) bool per motor; commands: channel name -> (R,) reference in SI;
    status 'ok', 'diverged' or 'euler-singularity' with a message; sensors: result.csv
    column name -> (R,) sensor reading held at each row (NaN before the sensor's first
    sample; rotorlab.scenario.sensors.SENSOR_COLUMNS), None without sensors; estimate:
    result.csv column name -> (R,) the estimator's output at each row
    (rotorlab.scenario.estimator.estimate_columns), None without an estimator; battery:
    result.csv column name -> (R,) the battery at each row (soc 0..1, battery_v terminal
    voltage [V], battery_a current [A], battery_w electrical power [W], battery_j energy
    drawn [J], battery_ocv_v open-circuit voltage [V], battery_rc_v the RC pair's voltage [V];
    rotorlab.sim.pack.BATTERY_COLUMNS), None without a battery.
    """

    scenario: Scenario
    t: np.ndarray
    state: np.ndarray
    rotor_speed: np.ndarray
    rotor_cmd: np.ndarray
    throttle: np.ndarray | None
    request: np.ndarray
    inner_ref: np.ndarray
    wrench: np.ndarray
    saturated: np.ndarray
    commands: dict[str, np.ndarray]
    status: str = "ok"
    message: str = ""
    sensors: dict[str, np.ndarray] | None = None
    estimate: dict[str, np.ndarray] | None = None
    battery: dict[str, np.ndarray] | None = None

    def __getattr__(self, name: str) -> np.ndarray:
        if name in STATE_NAMES:
            return self.state[:, STATE_NAMES.index(name)]
        raise AttributeError(name)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def position_w(self) -> np.ndarray:
        """(R, 3) [m]."""
        return self.state[:, 0:3]

    @property
    def euler(self) -> np.ndarray:
        """(R, 3) phi, theta, psi [rad]."""
        return self.state[:, 3:6]

    @property
    def velocity_b(self) -> np.ndarray:
        """(R, 3) [m/s] in body axes."""
        return self.state[:, 6:9]

    @property
    def rates_b(self) -> np.ndarray:
        """(R, 3) [rad/s] in body axes."""
        return self.state[:, 9:12]

    @property
    def velocity_w(self) -> np.ndarray:
        """(R, 3) [m/s] in world axes: R(phi, theta, psi) V_b, row by row."""
        r = euler_rotation_entries(*self.euler.T)
        v = self.velocity_b.T
        return np.column_stack(
            [r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2] for i in range(3)]
        )

    @property
    def euler_rates(self) -> np.ndarray:
        """(R, 3) phi_dot, theta_dot, psi_dot [rad/s]: T(phi, theta) omega_b, row by row
        (lecture eq 7; rotorlab.rotation.euler_rate_matrix)."""
        T = euler_rate_matrix(self.euler[:, 0], self.euler[:, 1])  # (3, 3, R): one matrix per row
        return np.einsum("ijr,rj->ri", T, self.rates_b)

    @property
    def rotor_rpm(self) -> np.ndarray:
        """(R, 4) [RPM]."""
        return units.rad_s_to_rpm(self.rotor_speed)

    @property
    def saturation_time_s(self) -> float:
        """Time [s] during which at least one motor command saturated."""
        if len(self.t) < 2:
            return 0.0
        return float(np.any(self.saturated, axis=1).sum() * (self.t[1] - self.t[0]))

    @property
    def wrench_shortfall(self) -> np.ndarray | None:
        """(R, 4) requested minus deliverable U1 [N], U2..U4 [N m] where the inverse mixer
        saturated (zero elsewhere); None when the motors were not driven by a wrench."""
        if self.scenario.actuation != "wrench":
            return None
        deliverable = (self.scenario.vehicle.mixer @ (self.rotor_cmd**2).T).T
        short = self.request - deliverable
        short[~np.any(self.saturated, axis=1)] = 0.0
        return short

    def columns(self) -> dict[str, np.ndarray]:
        """The result.csv columns in order (SI units, radians)."""
        cols: dict[str, np.ndarray] = {"t": self.t}
        for j, name in enumerate(STATE_NAMES):
            cols[name] = self.state[:, j]
        for i in range(4):
            cols[f"omega{i + 1}"] = self.rotor_speed[:, i]
        for i in range(4):
            cols[f"rpm{i + 1}"] = self.rotor_rpm[:, i]
        if self.throttle is not None:
            for i in range(4):
                cols[f"throttle{i + 1}"] = self.throttle[:, i]
        for name, values in self.commands.items():
            cols[f"cmd_{name}"] = values
        cols.update(self.sensors or {})
        cols.update(self.estimate or {})
        cols.update(self.battery or {})
        return cols
