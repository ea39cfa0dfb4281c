"""Fresh arrays of 1 MiB and more, in memory Linux may back with 2 MiB pages.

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

tracemalloc sees numpy's buffers (numpy registers them) but not a mapping of our own: while
it is tracing (its module imported and started), each block is registered with it as numpy's
would be, and unregistered when the block is freed, so that a memory measurement of a flight
still counts its outputs.
"""

from __future__ import annotations

import math
import mmap
import sys
import weakref

import numpy as np

#: the size of a transparent huge page on x86-64 and most arm64 kernels [bytes]
HUGE_PAGE_BYTES = 1 << 21
#: arrays from this size on are laid in huge pages [bytes]; smaller ones are plain np.empty (a
#: huge page would more than double their memory)
MIN_HUGE_BYTES = HUGE_PAGE_BYTES // 2

_ADVICE = getattr(mmap, "MADV_HUGEPAGE", None)
_FLAGS = getattr(mmap, "MAP_PRIVATE", 0) | getattr(mmap, "MAP_ANONYMOUS", 0)


def empty_large(shape: tuple[int, ...], dtype: type | np.dtype = np.float64) -> np.ndarray:
    """An uninitialised C-contiguous array of ``shape`` and ``dtype``; from whole huge pages
    where it takes at least MIN_HUGE_BYTES and the system has them."""
    dt = np.dtype(dtype)
    a = _mapped(shape, dt)
    return np.empty(shape, dtype=dt) if a is None else a


def zeros_large(shape: tuple[int, ...], dtype: type | np.dtype = np.float64) -> np.ndarray:
    """A zero-filled array as :func:`empty_large` gives. A fresh anonymous mapping is zero
    already (the system zeroes each page as it first maps it), so it is not written here;
    below MIN_HUGE_BYTES, or without huge pages, it is ``np.zeros``."""
    dt = np.dtype(dtype)
    a = _mapped(shape, dt)
    return np.zeros(shape, dtype=dt) if a is None else a


def _mapped(shape: tuple[int, ...], dt: np.dtype) -> np.ndarray | None:
    """An array of ``shape`` and ``dt`` in a fresh anonymous mapping advised as huge pages
    over whole 2 MiB stretches, or None where it is too small or the system cannot."""
    nbytes = math.prod(shape) * dt.itemsize
    if nbytes < MIN_HUGE_BYTES or _ADVICE is None or not _FLAGS:
        return None
    span = -(-nbytes // HUGE_PAGE_BYTES) * HUGE_PAGE_BYTES
    try:
        block = mmap.mmap(-1, span + HUGE_PAGE_BYTES, flags=_FLAGS)
    except OSError:
        return None
    raw = np.frombuffer(block, dtype=np.uint8)  # the array keeps the mapping alive
    start = -raw.ctypes.data % HUGE_PAGE_BYTES
    try:
        block.madvise(_ADVICE, start, span)
    except OSError:
        pass  # a kernel without transparent huge pages: small pages, as np.empty would have
    tracing = sys.modules.get("tracemalloc")
    if tracing is not None and tracing.is_tracing():
        _trace(block, raw.ctypes.data + start, nbytes)
    return raw[start : start + nbytes].view(dt).reshape(shape)


#: the tracemalloc domain numpy registers its buffers under (NPY_TRACE_DOMAIN)
NUMPY_TRACE_DOMAIN = 389047


def _trace(block: mmap.mmap, address: int, nbytes: int) -> None:
    """Register ``nbytes`` at ``address`` with tracemalloc until ``block`` is freed."""
    import ctypes

    api = ctypes.pythonapi
    api.PyTraceMalloc_Track.argtypes = (ctypes.c_uint, ctypes.c_size_t, ctypes.c_size_t)
    api.PyTraceMalloc_Untrack.argtypes = (ctypes.c_uint, ctypes.c_size_t)
    if api.PyTraceMalloc_Track(NUMPY_TRACE_DOMAIN, address, nbytes) == 0:
        weakref.finalize(block, api.PyTraceMalloc_Untrack, NUMPY_TRACE_DOMAIN, address)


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
