"""How the kernel's block functions are compiled.

``block_jit`` compiles a function over a block of vehicles (arrays (rows, L), one
vehicle per column) so that its loop over the L lanes runs in SIMD lanes:

- ``error_model="numpy"``: a float division by zero gives inf / NaN (caught by the
  kernel's state check) instead of a branch that raises, which would stop vectorisation;
- no aliasing: the array arguments are declared not to overlap (LLVM ``noalias``), so
  the loop needs no run-time overlap checks. **Callers must pass distinct arrays**
  (an output never a view of an input);
- no reference counting (``_nrt=False``): numba would otherwise count a reference to every
  array argument at the call's entry and exit, two atomic operations per array per call,
  which cost a single vehicle about 40 % of its step. Such a function cannot allocate;
  one that needs work arrays of its own says ``@block_jit(allocates=True)``;
- floating-point contraction (``fastmath={"contract"}``, nothing else of fast-math): a
  product and a sum become one fused multiply-add, rounded once instead of twice. The
  results are as accurate or more (each FMA is exact before its one rounding), they
  differ from the uncontracted ones in the last bits, and each pair is one instruction;
- 512-bit vectors preferred (LLVM's ``prefer-vector-width`` function attribute, set while the
  function is lowered): LLVM keeps to 256-bit vectors on CPUs with AVX-512 unless told
  otherwise (older ones clocked down for 512-bit work); on the development machine (Xeon,
  AVX-512) the hover-and-step batch ran 17 % faster per CPU-second with 512. A CPU without
  AVX-512 ignores the attribute.

A lane loop that stores to many rows of one array (the fused integrator step stores all
NX rows of the next state) needs LLVM's vectoriser to check at run time that those rows do
not overlap: one comparison per pair of rows, more than the 128 LLVM allows by default.
:data:`VECTORIZE_MEMORY_CHECKS` raises that limit for this process (LLVM's
``-vectorize-memory-check-threshold``) when this module is imported, before anything is
compiled; the checks cost a few hundred instructions per block call against tens of
thousands for the loop they guard.
"""

from __future__ import annotations

import llvmlite.binding as _llvm
from numba import njit
from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import register_pass
from numba.core.lowering import Lower
from numba.core.typed_passes import NativeLowering

#: the run-time memory checks LLVM's loop vectoriser may emit for one loop (its default: 128)
VECTORIZE_MEMORY_CHECKS = 1024
_llvm.set_option("rotorlab", f"-vectorize-memory-check-threshold={VECTORIZE_MEMORY_CHECKS}")

#: the fast-math flags of every block function: contraction into fused multiply-adds only
CONTRACT = {"contract"}


#: the SIMD width [bits] LLVM's vectoriser is asked to prefer in the block functions' lane loops
VECTOR_WIDTH_BITS = 512
_VECTOR_WIDTH_ATTRIBUTE = f'"prefer-vector-width"="{VECTOR_WIDTH_BITS}"'


class _WideLower(Lower):
    """numba's lowering, with LLVM's ``prefer-vector-width`` attribute on the function."""

    def pre_lower(self):
        super().pre_lower()
        # a string attribute llvmlite's FunctionAttributes does not list: it is written into
        # the function's definition as it is
        set.add(self.function.attributes, _VECTOR_WIDTH_ATTRIBUTE)


@register_pass(mutates_CFG=True, analysis_only=False)
class _WideLowering(NativeLowering):
    """numba's native lowering pass with :class:`_WideLower`."""

    _name = "rotorlab_wide_lowering"

    @property
    def lowering_class(self):
        return _WideLower


def _wide_pipeline(state, noalias: bool):
    state.flags.noalias = noalias
    pm = DefaultPassBuilder.define_nopython_pipeline(state)
    pm.passes = [(_WideLowering, "native lowering, preferring wide vectors") if cls is NativeLowering
                 else (cls, what) for cls, what in pm.passes]  # fmt: skip
    pm.finalize()
    return [pm]


class NoAliasCompiler(CompilerBase):
    """numba's nopython pipeline with the ``noalias`` flag set on the function's arguments and
    :data:`VECTOR_WIDTH_BITS` preferred."""

    def define_pipelines(self):
        return _wide_pipeline(self.state, True)


class WideCompiler(CompilerBase):
    """numba's nopython pipeline with :data:`VECTOR_WIDTH_BITS` preferred."""

    def define_pipelines(self):
        return _wide_pipeline(self.state, False)


def lane_jit(fn):
    """Compile a function over the lanes of a block whose arrays may be one and the same
    (cached on disk, no reference counting, ``error_model="numpy"`` so that its divisions
    vectorise, contraction; no ``noalias``): the sensors' and the estimators' steps."""
    return njit(cache=True, error_model="numpy", _nrt=False, fastmath=CONTRACT,
                pipeline_class=WideCompiler)(fn)  # fmt: skip


def lane_step(fn):
    """Compile a function of one lane (tuples of scalars in and out, rotorlab.dynamics.lane) that
    the block functions call, typed and compiled once and inlined by LLVM into every caller
    (``forceinline``: LLVM's ``alwaysinline``), so that a lane loop calling it still runs in SIMD
    lanes. numba's own ``inline="always"`` would copy its IR into each call site before typing,
    and the fused integrator step calls the derivative four times: typing four copies took
    three times as long to compile."""
    return njit(cache=True, error_model="numpy", _nrt=False, fastmath=CONTRACT, forceinline=True)(fn)


def block_jit(fn=None, *, allocates: bool = False, inline: bool = True):
    """Compile a block function (cached on disk, vectorisable lane loop, no aliasing,
    contraction, no reference counting unless it ``allocates``); ``@block_jit``,
    ``@block_jit(allocates=True)`` or, for a rarely taken path that should stay a call of
    its own, ``@block_jit(inline=False)``.

    A block function that does not allocate is also inlined by LLVM into its callers
    (``forceinline``; LLVM keeps its arguments' ``noalias`` as alias scopes, so its loop still
    vectorises without run-time checks): the flight loop calls a dozen block functions a
    step, and a call passes each array as its nine fields. Inlined, a single vehicle's step
    went from 372 to 321 ns and a block's from 65 to 58 ns per vehicle (load 1.5, one
    thread); the first compilation took no longer."""

    def compile_(f):
        return njit(cache=True, error_model="numpy", pipeline_class=NoAliasCompiler, _nrt=allocates,
                    fastmath=CONTRACT, forceinline=inline and not allocates)(f)  # fmt: skip

    return compile_ if fn is None else compile_(fn)
