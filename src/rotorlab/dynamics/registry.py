"""The model family: one entry per model, the one place that says what a model is.

Importing this module imports no compiled code: an entry names the module that holds
the model's compiled block functions (``derivative``, ``to_canonical``, ``project``,
``status``), which the simulator imports when it flies that model.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType


@dataclass(frozen=True)
class ModelEntry:
    """A model: its file name, kernel id, the module of its compiled functions and its
    coordinates (quaternion or Euler attitude, world or body velocity, Euler or body rates)."""

    name: str
    id: int
    module: str
    quaternion: bool
    world_velocity: bool
    euler_rates: bool
    summary: str

    @property
    def euler(self) -> bool:
        """True for Euler-angle attitude (singular at theta = +-90 deg)."""
        return not self.quaternion

    def compiled(self) -> ModuleType:
        """The module of the model's compiled block functions (imports numba)."""
        return importlib.import_module(self.module)


MODELS: dict[str, ModelEntry] = {
    e.name: e
    for e in (
        ModelEntry("body", 0, "rotorlab.dynamics.body", False, False, False,
                   "body-frame Newton-Euler (lecture eq 35-37)"),
        ModelEntry("hybrid", 1, "rotorlab.dynamics.hybrid", False, True, False,
                   "H-frame: world translation, body rotation (lecture eq 38-44)"),
        ModelEntry("simplified", 2, "rotorlab.dynamics.simplified", False, True, True,
                   "Euler accelerations J^-1 U (lecture eq 45)"),
        ModelEntry("hover-linear", 3, "rotorlab.dynamics.hover_linear", False, True, True,
                   "linearised about hover (lecture eq 46)"),
        ModelEntry("quaternion", 4, "rotorlab.dynamics.quaternion", True, False, False,
                   "body-frame physics with a unit quaternion attitude"),
    )
}  # fmt: skip

MODEL_NAMES: tuple[str, ...] = tuple(MODELS)


def model_entry(name: str) -> ModelEntry:
    """The entry of a model by name (ValueError naming the choices otherwise)."""
    try:
        return MODELS[name]
    except KeyError:
        raise ValueError(f"model: got {name!r}, expected one of {', '.join(MODELS)}") from None
