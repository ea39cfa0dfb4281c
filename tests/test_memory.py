"""The kernel's fresh arrays (rotorlab.sim.memory): shapes, alignment, independence, and the
outputs allocated from them."""

from __future__ import annotations

import gc
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rotorlab.sim.memory import HUGE_PAGE_BYTES, MIN_HUGE_BYTES, carve, empty_large, zeros_large
from rotorlab.sim.outputs import ROW_ARRAYS, allocate_outputs, blank_unwritten


@pytest.mark.parametrize("shape", [(0,), (3, 5), (HUGE_PAGE_BYTES // 8 + 123,), (2, 300_001, 4)])
@pytest.mark.parametrize("dtype", [np.float64, np.uint8, np.int64])
def test_empty_large_is_a_plain_contiguous_writeable_array(shape, dtype):
    a = empty_large(shape, dtype)
    assert a.shape == shape and a.dtype == dtype
    assert a.flags.c_contiguous and a.flags.writeable and a.flags.aligned
    a[...] = 7
    assert np.all(a == 7)
    b = a.copy()
    assert np.array_equal(a, b)


@pytest.mark.parametrize("nbytes", [MIN_HUGE_BYTES, HUGE_PAGE_BYTES + 8, 2 * HUGE_PAGE_BYTES])
def test_a_large_array_starts_on_a_huge_page_where_the_system_has_them(nbytes):
    import mmap

    a = empty_large((nbytes // 8,))
    if not hasattr(mmap, "MADV_HUGEPAGE"):
        pytest.skip("no madvise(MADV_HUGEPAGE) here: the array is plain np.empty")
    assert a.ctypes.data % HUGE_PAGE_BYTES == 0
    a[...] = 3.0  # the last huge page, partly used, is the array's to write
    assert a[-1] == 3.0


@pytest.mark.parametrize("shape", [(3, 5), (MIN_HUGE_BYTES // 8 - 1,), (MIN_HUGE_BYTES // 8,), (10_001, 14)])
def test_zeros_large_is_all_zero_every_time(shape):
    """Fresh mappings are zero without being written; one array written and freed leaves the
    next one zero all the same."""
    for _ in range(3):
        a = zeros_large(shape)
        assert a.shape == shape and a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable
        assert not a.any()
        a[...] = 5.0
        del a


def test_two_large_arrays_do_not_share_memory():
    a = empty_large((HUGE_PAGE_BYTES // 4,))
    b = empty_large((HUGE_PAGE_BYTES // 4,))
    a[...] = 1.0
    b[...] = 2.0
    assert not np.shares_memory(a, b)
    assert np.all(a == 1.0) and np.all(b == 2.0)


def _huge_pages() -> bool:
    import mmap

    return hasattr(mmap, "MADV_HUGEPAGE") and empty_large((MIN_HUGE_BYTES,), np.uint8).ctypes.data % (
        HUGE_PAGE_BYTES) == 0  # fmt: skip


def test_a_freed_large_array_s_pages_serve_the_next_one_of_its_size():
    """The next array of the same size gets the freed one's mapping (no fresh pages to find and
    zero); an array of another size does not."""
    from rotorlab.sim import memory

    if not _huge_pages():
        pytest.skip("no huge pages here: large arrays are plain np.empty")
    gc.collect()
    memory._pool.clear()  # room to keep the mapping whatever earlier tests left there
    a = empty_large((HUGE_PAGE_BYTES // 8 + 5,))
    where = a.ctypes.data
    a[...] = 4.0
    del a
    b = empty_large((HUGE_PAGE_BYTES // 8 + 9,))  # the same two huge pages
    assert b.ctypes.data == where
    c = empty_large((3 * HUGE_PAGE_BYTES // 8,))  # three: a fresh mapping
    assert not np.shares_memory(b, c)


def test_a_mapping_is_not_reused_while_any_view_of_its_array_lives():
    gc.collect()
    a = empty_large((HUGE_PAGE_BYTES // 8,))
    tail = a[100:].reshape(-1, 4)[::2]
    tail[...] = 9.0
    del a
    gc.collect()
    b = empty_large((HUGE_PAGE_BYTES // 8,))
    b[...] = 1.0
    assert not np.shares_memory(b, tail)
    assert np.all(tail == 9.0)


def test_the_kept_mappings_stay_within_their_bound():
    from rotorlab.sim import memory

    gc.collect()
    n = memory.POOL_BYTES // (4 * HUGE_PAGE_BYTES) + 3  # of 6 MiB each: more than the bound holds
    arrays = [empty_large((3 * HUGE_PAGE_BYTES // 8,)) for _ in range(n)]
    del arrays
    gc.collect()
    assert sum(span for span, _ in memory._pool) <= memory.POOL_BYTES
    huge = empty_large((memory.POOL_BYTES // 8 + 1,))  # larger than the bound: never kept
    del huge
    gc.collect()
    assert all(span <= memory.POOL_BYTES for span, _ in memory._pool)


shapes = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 700), st.integers(0, 13)), min_size=1,
                  max_size=8)
dtypes = st.sampled_from([np.float64, np.uint8, np.int64])


@settings(max_examples=60, deadline=None)
@given(shapes=shapes, kinds=st.lists(dtypes, min_size=8, max_size=8), scale=st.sampled_from([1, 100]))
def test_carved_arrays_are_disjoint_aligned_and_hold_what_is_written(shapes, kinds, scale):
    spec = {f"a{i}": ((n, r * scale, k), kinds[i]) for i, (n, r, k) in enumerate(shapes)}
    arrays = carve(spec)
    assert list(arrays) == list(spec)
    for name, (shape, dtype) in spec.items():
        a = arrays[name]
        assert a.shape == shape and a.dtype == dtype and a.flags.c_contiguous and a.flags.writeable
        assert a.size == 0 or a.ctypes.data % 64 == 0
    for (_, a), (_, b) in itertools.combinations(arrays.items(), 2):
        assert not np.shares_memory(a, b)
    for i, a in enumerate(arrays.values()):
        a[...] = i + 1
    for i, a in enumerate(arrays.values()):
        assert np.all(a == i + 1)


@pytest.mark.parametrize("n, n_rows", [(1, 10_001), (3, 7), (2, 0)])
def test_outputs_come_blank_and_their_row_arrays_are_disjoint(n, n_rows):
    out = allocate_outputs(n, n_rows, 100, n_sensor_cols=5, n_estimate_cols=3, n_battery_cols=2)
    rows = {name: getattr(out, name) for name in (*ROW_ARRAYS, "sensors", "estimate", "battery")}
    for name, a in rows.items():
        assert a.shape[:2] == (n, n_rows)
        if name == "saturated":
            assert a.dtype == np.uint8 and not a.any()
        else:
            assert np.isnan(a).all()
    for (_, a), (_, b) in itertools.combinations(rows.items(), 2):
        assert not np.shares_memory(a, b)


def test_unblanked_outputs_keep_their_optional_rows_blank_and_blank_what_a_flight_left():
    out = allocate_outputs(2, 6, 5, n_sensor_cols=2, n_estimate_cols=1, blank=False)
    assert np.isnan(out.sensors).all() and np.isnan(out.estimate).all()
    for name in ROW_ARRAYS:
        getattr(out, name)[...] = 1
    out.n_rec[:] = (6, 2)  # the second vehicle stopped after two rows
    blank_unwritten(out)
    for name in ROW_ARRAYS:
        a = getattr(out, name)
        assert np.all(a[0] == 1) and np.all(a[1, :2] == 1)
        assert (not a[1, 2:].any()) if a.dtype == np.uint8 else np.isnan(a[1, 2:]).all()


def test_tracemalloc_counts_a_large_block_while_it_lives():
    import gc
    import tracemalloc

    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        a = empty_large((3 * HUGE_PAGE_BYTES // 8,))
        during = tracemalloc.get_traced_memory()[0]
        del a
        gc.collect()
        after = tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()
    assert during - before >= 3 * HUGE_PAGE_BYTES
    assert after - before < HUGE_PAGE_BYTES
