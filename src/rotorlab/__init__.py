"""rotorlab: quadrotor models, simulation and control, flown from plain files.

>>> import rotorlab
>>> result = rotorlab.simulate(rotorlab.load_scenario("examples/quadsim_demo.toml"))

The public names load on first use (PEP 562): ``import rotorlab`` imports neither
numba nor the plotting, sweep or control-analysis libraries.
"""

import sys as _sys
from importlib import import_module as _import_module
from types import ModuleType as _ModuleType

from ._numba_cache import configure as _configure_numba_cache

# before any submodule: numba's cache folder is set when (and if) numba is imported
_configure_numba_cache()

__all__ = ["InputError", "Result", "Scenario", "Vehicle", "load_scenario", "load_vehicle", "simulate"]
__version__ = "0.1.0"

#: public name -> the submodule that defines it
_LAZY = {
    "InputError": "errors",
    "Result": "output.result",
    "Scenario": "scenario.build",
    "load_scenario": "scenario.build",
    "simulate": "sim.simulate",
    "Vehicle": "vehicle",
    "load_vehicle": "vehicle.build",
}


def __getattr__(name: str):
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(_import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


class _Package(_ModuleType):
    """A public name stays what it names: ``rotorlab.simulate`` is the function, as it always
    was. Importing a submodule binds it on its package, so a submodule named like a public
    name (there was a ``rotorlab/simulate.py``) would rebind that name to the module; the
    value is then taken from the module instead."""

    def __setattr__(self, name: str, value) -> None:
        if name in _LAZY and isinstance(value, _ModuleType) and hasattr(value, name):
            value = getattr(value, name)
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package
