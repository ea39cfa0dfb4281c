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
    "Result": "result",
    "Scenario": "scenario",
    "load_scenario": "scenario",
    "simulate": "simulate",
    "Vehicle": "vehicle",
    "load_vehicle": "vehicle",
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
    """``rotorlab.simulate`` is the function, as it always was, even after the submodule
    ``rotorlab.simulate`` is imported (which would otherwise rebind the name to the module)."""

    def __setattr__(self, name: str, value) -> None:
        if name in _LAZY and _LAZY[name] == name and isinstance(value, _ModuleType):
            value = getattr(value, name)
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Package
