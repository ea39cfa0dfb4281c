"""Start-up cost: ``import rotorlab`` and the CLI's quick answers load no heavy library.

Each check runs in a fresh interpreter and reads ``sys.modules`` (no wall-clock
assertions). numba is left out of the checks that load a vehicle or a scenario: vehicle
parsing still reaches numba through rotorlab.rotation.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from subprocess_env import cli_env

ROOT = Path(__file__).resolve().parents[1]

#: the libraries that cost a noticeable part of a second to import
HEAVY = ("numba", "matplotlib", "dask", "distributed", "control")
ANALYSIS = ("matplotlib", "dask", "distributed", "control")


def loaded_after(code: str, env: dict[str, str] | None = None) -> set[str]:
    """Top-level packages in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    script = (
        f"{code}\n"
        "import json, sys\n"
        "print(json.dumps(sorted({name.split('.')[0] for name in sys.modules})))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, env=env or cli_env(),
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return set(json.loads(proc.stdout.splitlines()[-1]))


def run_cli(*args: str) -> str:
    """The CLI run in-process (exit caught), so that its imports can be listed after it."""
    return (
        f"import sys\nsys.argv = ['rotorlab', *{list(args)!r}]\n"
        "from rotorlab.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
    )


def test_import_rotorlab_is_light() -> None:
    loaded = loaded_after("import rotorlab")
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_import_cli_and_help_are_light() -> None:
    helps = (run_cli("--help"), run_cli("run", "--help"), run_cli("schema", "--help"))
    for code in ("import rotorlab.cli", *helps):
        loaded = loaded_after(code)
        assert not loaded & set(HEAVY), (code, sorted(loaded & set(HEAVY)))


@pytest.mark.parametrize(
    "args",
    [
        ("vehicle", "quadsim-plus"),
        ("vehicle", "no-such-name"),
        ("run", "examples/no-such-file.toml"),
        ("linearize", "examples/figure8_lqr.toml", "--method", "no-such-method"),
        ("schema", "scenario"),
        ("init", "--help"),
    ],
)
def test_quick_cli_answers_load_no_analysis_library(args: tuple[str, ...]) -> None:
    loaded = loaded_after(run_cli(*args))
    assert not loaded & set(ANALYSIS), sorted(loaded & set(ANALYSIS))


def test_parsing_an_lqr_scenario_does_not_import_python_control() -> None:
    code = (
        "import rotorlab\n"
        "sc = rotorlab.load_scenario('examples/figure8_lqr.toml')\n"
        "assert sc.controller == 'lqr'\n"
    )
    loaded = loaded_after(code)
    assert "control" not in loaded
    assert not loaded & set(ANALYSIS), sorted(loaded & set(ANALYSIS))


def test_public_names_load_on_first_use() -> None:
    code = (
        "import rotorlab.sim.simulate\n"  # the module that defines it first: the name is the function
        "import rotorlab\n"
        "assert callable(rotorlab.simulate) and rotorlab.simulate.__name__ == 'simulate'\n"
        "assert rotorlab.simulate is rotorlab.sim.simulate.simulate\n"
        "for name in rotorlab.__all__ + ['__version__']:\n"
        "    assert name in dir(rotorlab), name\n"
        "    getattr(rotorlab, name)\n"
        "assert issubclass(rotorlab.InputError, Exception)\n"
        "try:\n    rotorlab.no_such_name\nexcept AttributeError:\n    pass\n"
        "else:\n    raise AssertionError('no AttributeError')\n"
    )
    loaded_after(code)


@pytest.mark.parametrize("before", ["", "import numba"])
def test_numba_cache_folder_is_set_when_numba_loads(tmp_path: Path, before: str) -> None:
    """Whether numba is imported before rotorlab or later, by a compiled module (after a
    mere look-up of it), its cache is the source-keyed folder under $XDG_CACHE_HOME/rotorlab."""
    env = {k: v for k, v in cli_env().items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    code = (
        f"{before}\n"
        "import rotorlab\n"
        "import importlib.util; importlib.util.find_spec('numba')\n"
        "import rotorlab._numba_cache as nc\n"
        "import rotorlab.rotation\n"
        "import numba\n"
        f"expected = os.path.join({str(tmp_path)!r}, 'rotorlab', 'numba-' + nc.source_hash())\n"
        "assert numba.config.CACHE_DIR == expected, (numba.config.CACHE_DIR, expected)\n"
        "assert not any(type(f).__name__ == '_AfterNumbaImport' for f in sys.meta_path)\n"
    )
    loaded_after("import os, sys\n" + code, env=env)
    assert os.path.isdir(tmp_path / "rotorlab")


@pytest.mark.parametrize("before", ["", "import numba"])
def test_loading_a_kernel_does_not_import_scipy_linalg(before: str) -> None:
    """numba's BLAS check runs on scipy.linalg.cython_blas alone: a cached function loads
    without the package scipy.linalg, numba still knows it has a BLAS, and a later import of
    the module (scipy's, or numba compiling np.dot) gets the package and the same module."""
    code = (
        f"{before}\n"
        "import sys\n"
        "import numpy as np\n"
        "import rotorlab\n"
        "from rotorlab.dynamics.trig import sincos_array\n"
        "s, c = np.empty(2), np.empty(2)\n"
        "sincos_array(np.array([0.0, 1.0]), s, c)\n"
        "assert abs(s[1] - np.sin(1.0)) < 1e-15\n"
        "import numba.np.arraymath\n"
        "assert numba.np.arraymath._HAVE_BLAS\n"
        "assert 'scipy.linalg' not in sys.modules, 'scipy.linalg imported'\n"
        "assert 'scipy.linalg.cython_blas' not in sys.modules\n"
        "import numba\n"
        "dot = numba.njit(lambda a, b: np.dot(a, b))\n"
        "assert np.array_equal(dot(np.eye(3), np.arange(9.0).reshape(3, 3)), np.arange(9.0).reshape(3, 3))\n"
        "import scipy.linalg.cython_blas\n"
        "assert scipy.linalg.cython_blas is sys.modules['scipy.linalg.cython_blas']\n"
        "assert np.allclose(scipy.linalg.solve(2 * np.eye(2), np.ones(2)), 0.5)\n"
    )
    loaded_after(code)
