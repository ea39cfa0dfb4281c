"""Where numba keeps rotorlab's compiled kernels.

numba invalidates a cached function only when its own source file changes, not when a
function it calls (in another module) does. rotorlab's kernel calls across modules, so
the cache lives in a directory keyed by a hash of the whole package's source: any change
anywhere gives a fresh cache, and an unchanged install reuses its compiled code.
Set NUMBA_CACHE_DIR to choose the place yourself.

``import rotorlab`` does not import numba (it costs a third of a second): :func:`configure`
sets the folder at once when numba is already imported, and otherwise right after numba's
own import finishes, which is before any rotorlab module can decorate a kernel with it.
At that moment it also runs numba's check for a BLAS without importing all of scipy.linalg
(:func:`_check_blas_lightly`).
"""

from __future__ import annotations

import os
import sys

STALE_AFTER_S = 86400.0

_configured = False


def source_hash() -> str:
    """A short hash of every .py file of the package (names and contents)."""
    import hashlib
    from pathlib import Path

    root = Path(__file__).parent
    h = hashlib.sha1()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def configure() -> None:
    """Point numba's cache at ``$XDG_CACHE_HOME/rotorlab/numba-<hash>`` (unless NUMBA_CACHE_DIR
    is set) and make its BLAS check light (:func:`_check_blas_lightly`).

    Idempotent and cheap (numba is not imported here): with numba already imported both are
    done now, otherwise as soon as numba's import completes.
    """
    global _configured
    if _configured:
        return
    _configured = True
    numba = sys.modules.get("numba")
    if numba is not None:
        _after_numba(numba)
    else:
        sys.meta_path.insert(0, _AfterNumbaImport())


def _after_numba(numba) -> None:
    if not os.environ.get("NUMBA_CACHE_DIR"):
        _set_cache_dir(numba)
    _check_blas_lightly()


def _set_cache_dir(numba) -> None:
    import shutil
    import time
    from pathlib import Path

    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "rotorlab"
    target = base / f"numba-{source_hash()}"
    try:
        target.mkdir(parents=True, exist_ok=True)
        # caches of other sources, unused for a day, go (a running process may still
        # be using a recent one)
        for old in base.glob("numba-*"):
            if old != target and time.time() - old.stat().st_mtime > STALE_AFTER_S:
                shutil.rmtree(old, ignore_errors=True)
    except OSError:
        return  # unwritable home: numba falls back to compiling each run
    numba.config.CACHE_DIR = str(target)


_BLAS_MODULE = "scipy.linalg.cython_blas"


def _check_blas_lightly() -> None:
    """Let numba see that a BLAS is there without importing the whole of scipy.linalg.

    numba imports ``numba.np.arraymath`` when it loads its first function (a cached kernel
    too), and that module checks for a BLAS by importing scipy.linalg.cython_blas: with it
    the package scipy.linalg and its dependencies, about 0.12 s of a warm ``rotorlab run``
    on the development machine, for a kernel that calls no BLAS. Here that one extension
    module is loaded on its own, numba's check is run on it, and it is forgotten again:
    a later ``import scipy.linalg.cython_blas`` (numba compiling ``np.dot``, scipy itself)
    imports the package as usual and gets the same module. Anything unexpected (another
    scipy layout, numba's array functions already loaded) leaves numba to import it itself.
    """
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return
    try:
        from importlib.machinery import PathFinder
        from importlib.util import module_from_spec

        import scipy

        spec = PathFinder.find_spec(_BLAS_MODULE, [os.path.join(os.path.dirname(scipy.__file__), "linalg")])
        if spec is None or spec.loader is None:
            return
        module = module_from_spec(spec)
        spec.loader.exec_module(module)
    except Exception:  # noqa: BLE001 - numba's own check still runs, the slow way
        return
    sys.modules[_BLAS_MODULE] = module
    try:
        import numba.np.arraymath  # noqa: F401 - runs numba's BLAS check on the module above
    finally:
        if sys.modules.get(_BLAS_MODULE) is module and "scipy.linalg" not in sys.modules:
            del sys.modules[_BLAS_MODULE]


class _AfterNumbaImport:
    """A meta path finder for ``numba`` alone: it finds numba with the other finders and
    runs :func:`_after_numba` once numba's module has run (its ``config`` then complete, no
    ``@njit(cache=True)`` of rotorlab run yet), then leaves ``sys.meta_path``. A spec
    only looked up (``importlib.util.find_spec``) and never loaded changes nothing."""

    def find_spec(self, fullname, path, target=None):
        if fullname != "numba":
            return None
        spec = None
        for finder in sys.meta_path:
            find = getattr(finder, "find_spec", None)
            if finder is not self and find is not None:
                if (spec := find(fullname, path, target)) is not None:
                    break
        loader = getattr(spec, "loader", None)
        run = getattr(loader, "exec_module", None)
        if run is None or "exec_module" in getattr(loader, "__dict__", {"exec_module": run}):
            return spec  # not found, or an unusual loader: numba keeps its default cache

        def exec_module(module) -> None:
            try:
                run(module)
            finally:
                del loader.exec_module  # the loader's own method again
            if self in sys.meta_path:
                sys.meta_path.remove(self)
            _after_numba(module)

        loader.exec_module = exec_module
        return spec
