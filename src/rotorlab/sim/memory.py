"""Arrays of 1 MiB and more, in memory Linux may back with 2 MiB pages, reused from flight to flight.

The first write to each 4 KiB page of a freshly allocated array is a page fault: the
kernel stops the program, finds and zeroes a page and maps it. A flight's outputs and
references are written once, right after they are allocated, so a single vehicle's
10 s flight recorded at 1 kHz (about 3 MiB of outputs and 1.1 MiB of references) took
some 700 faults per ``simulate()`` call, about 1.3 ms of its 8 ms on the development
machine (a virtual machine, where a fault costs about 2 us).

:func:`empty_large` gives arrays of at least :data:`MIN_HUGE_BYTES` (1 MiB) from an anonymous
private mapping advised as transparent huge pages (``madvise(MADV_HUGEPAGE)``) over whole
2 MiB stretches, as many as the array needs, its last one only partly used: one fault then
maps 2 MiB, and at most 2 MiB of memory (never more than the array's own size) is spent
beyond the array. The demo's 2.9 MB of outputs took one huge page and some 200 small ones
before, 0.6-0.76 ms of first writes, and take two huge pages now, 0.18-0.25 ms (an isolated
probe of the same sizes, load 0.2). The stretches are aligned within the mapping, which
reserves (but never touches) 2 MiB of address space more. numpy itself advises huge pages
for arrays of 4 MiB and more, without rounding up; this extends it to the sizes a single
flight's outputs have. Where the system offers no huge pages (another OS, transparent huge
pages off) the arrays are plain ``np.empty``.

A mapping whose arrays have all been freed is kept for the next array of the same size (up to
:data:`POOL_BYTES` of them in all, the most recently freed first): a program that flies one
scenario after another reuses its last flight's pages, which are mapped already, instead of
having the system find and zero fresh ones for every flight. A reused mapping holds whatever
its last arrays held: :func:`empty_large` hands it out as it is (an uninitialised array, as
``np.empty`` gives), :func:`zeros_large` zeroes it first. The demo's ``simulate()`` in a loop
took three faults a call before, three fresh huge pages (the first write to one cost about
0.13 ms on the development machine), and takes none.

tracemalloc sees numpy's buffers (numpy registers them) but not a mapping of our own: while
it is tracing (its module imported and started), each array's block is registered with it as
numpy's would be while the array lives, and unregistered when the array is freed, so that a
memory measurement of a flight still counts its outputs.
"""

from __future__ import annotations

import math
import mmap
import sys
import threading
import weakref

import numpy as np

#: the size of a transparent huge page on x86-64 and most arm64 kernels [bytes]
HUGE_PAGE_BYTES = 1 << 21
#: arrays from this size on are laid in huge pages [bytes]; smaller ones are plain np.empty (a
#: huge page would more than double their memory)
MIN_HUGE_BYTES = HUGE_PAGE_BYTES // 2

#: the most memory [bytes] the mappings kept for reuse may hold together (a mapping larger than
#: this is never kept)
POOL_BYTES = 32 << 20

_ADVICE = getattr(mmap, "MADV_HUGEPAGE", None)
_FLAGS = getattr(mmap, "MAP_PRIVATE", 0) | getattr(mmap, "MAP_ANONYMOUS", 0)


def empty_large(shape: tuple[int, ...], dtype: type | np.dtype = np.float64) -> np.ndarray:
    """An uninitialised C-contiguous array of ``shape`` and ``dtype``; from whole huge pages
    where it takes at least MIN_HUGE_BYTES and the system has them."""
    dt = np.dtype(dtype)
    got = _mapped(shape, dt)
    return np.empty(shape, dtype=dt) if got is None else got[0]


def zeros_large(shape: tuple[int, ...], dtype: type | np.dtype = np.float64) -> np.ndarray:
    """A zero-filled array as :func:`empty_large` gives. A fresh anonymous mapping is zero
    already (the system zeroes each page as it first maps it), so only a reused one is written
    here; below MIN_HUGE_BYTES, or without huge pages, it is ``np.zeros``."""
    dt = np.dtype(dtype)
    got = _mapped(shape, dt)
    if got is None:
        return np.zeros(shape, dtype=dt)
    a, fresh = got
    if not fresh:
        a[...] = 0
    return a


#: mappings whose arrays have all been freed, (span [bytes], mapping), the most recent last
_pool: list[tuple[int, mmap.mmap]] = []
#: reentrant: a mapping may come back (its last array collected) while this thread takes one
_pool_lock = threading.RLock()


def _take(span: int) -> mmap.mmap | None:
    """A kept mapping of ``span`` bytes of huge pages (the most recently freed), or None."""
    with _pool_lock:
        for i in range(len(_pool) - 1, -1, -1):
            if _pool[i][0] == span:
                return _pool.pop(i)[1]
    return None


def _give_back(block: mmap.mmap, span: int) -> None:
    """Keep ``block`` (its arrays all freed) for reuse while the kept ones stay within POOL_BYTES;
    else let it go (unmapped when the last reference to it goes)."""
    with _pool_lock:
        if sum(s for s, _ in _pool) + span <= POOL_BYTES:
            _pool.append((span, block))


def _mapped(shape: tuple[int, ...], dt: np.dtype) -> tuple[np.ndarray, bool] | None:
    """An array of ``shape`` and ``dt`` over whole 2 MiB stretches of an anonymous mapping advised
    as huge pages, and whether the mapping is fresh (zero) rather than reused; None where it is
    too small or the system cannot. The mapping is kept for reuse when ``raw``, the array over
    all of it, is freed: every array cut from it holds ``raw`` as its base (numpy takes a view's
    base back to the first array whose own base is not an array), so that is when the last of
    them goes."""
    nbytes = math.prod(shape) * dt.itemsize
    if nbytes < MIN_HUGE_BYTES or _ADVICE is None or not _FLAGS:
        return None
    span = -(-nbytes // HUGE_PAGE_BYTES) * HUGE_PAGE_BYTES
    block = _take(span)
    fresh = block is None
    if fresh:
        try:
            block = mmap.mmap(-1, span + HUGE_PAGE_BYTES, flags=_FLAGS)
        except OSError:
            return None
    raw = np.frombuffer(block, dtype=np.uint8)  # the array keeps the mapping alive
    start = -raw.ctypes.data % HUGE_PAGE_BYTES
    if fresh:
        try:
            block.madvise(_ADVICE, start, span)
        except OSError:
            pass  # a kernel without transparent huge pages: small pages, as np.empty would have
    if span <= POOL_BYTES:
        weakref.finalize(raw, _give_back, block, span).atexit = False
    tracing = sys.modules.get("tracemalloc")
    if tracing is not None and tracing.is_tracing():
        _trace(raw, raw.ctypes.data + start, nbytes)
    return raw[start : start + nbytes].view(dt).reshape(shape), fresh


#: the tracemalloc domain numpy registers its buffers under (NPY_TRACE_DOMAIN)
NUMPY_TRACE_DOMAIN = 389047


def _trace(owner: np.ndarray, address: int, nbytes: int) -> None:
    """Register ``nbytes`` at ``address`` with tracemalloc until ``owner`` is freed."""
    import ctypes

    api = ctypes.pythonapi
    api.PyTraceMalloc_Track.argtypes = (ctypes.c_uint, ctypes.c_size_t, ctypes.c_size_t)
    api.PyTraceMalloc_Untrack.argtypes = (ctypes.c_uint, ctypes.c_size_t)
    if api.PyTraceMalloc_Track(NUMPY_TRACE_DOMAIN, address, nbytes) == 0:
        weakref.finalize(owner, api.PyTraceMalloc_Untrack, NUMPY_TRACE_DOMAIN, address)


def carve(block_shapes: dict[str, tuple[tuple[int, ...], type | np.dtype]]) -> dict[str, np.ndarray]:
    """Uninitialised C-contiguous arrays of the given shapes and dtypes, laid one after
    another (each on a 64-byte boundary) in one :func:`empty_large` block, so that arrays
    too small to reach a huge page alone share them."""
    layout = []
    offset = 0
    for name, (shape, dtype) in block_shapes.items():
        dt = np.dtype(dtype)
        nbytes = math.prod(shape) * dt.itemsize
        layout.append((name, shape, dt, offset, nbytes))
        offset += -(-nbytes // 64) * 64
    raw = empty_large((offset + 64,), np.uint8)
    skew = -raw.ctypes.data % 64
    return {name: raw[skew + off : skew + off + nbytes].view(dt).reshape(shape)
            for name, shape, dt, off, nbytes in layout}  # fmt: skip
