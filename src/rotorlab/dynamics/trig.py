"""sin, cos, atan2 and asin that vectorise: the kernel's trigonometry, within a rounding or
two of the C library.

numba's ``np.sin`` / ``np.cos`` become calls into the C library one value at a time (the
pip build of llvmlite has no vector math library), which stops a loop over a batch of
vehicles from running in SIMD lanes. :func:`sincos` is plain arithmetic instead:
Cody-Waite reduction by pi/2 in three parts, then fdlibm's minimax polynomials of sin
and cos on [-pi/4, pi/4], and the quadrant chosen by arithmetic, not branches.

Within 2.3e-16 absolute of the C library on 1e6 random angles in [-1e4, 1e4] rad; the
error grows with |x| as the reduction loses bits (2.1e-15 at 1.6e6 rad; tests/test_trig.py).
Complex arguments (complex-step differentiation) use np.sin and np.cos, chosen when the
function is compiled.

:func:`rotate_trig` turns the sine and cosine of an angle into those of the angle plus a
small increment (at most pi/4) by angle addition, with the kernel polynomials alone
(:func:`sincos_small`): about half the work of :func:`sincos`, and a shorter chain of
dependent operations. The fused RK4 step (rotorlab.sim.kernel_template) takes its stages'
trigonometry so from the step's start.

:func:`atan2` (and :func:`asin` through it) reduces to atan(t), t = min(|x|, |y|) / max(|x|,
|y|) in [0, 1], and t above 0.66 once more to (t - 1) / (t + 1) plus pi/4; atan is then
Cephes' rational minimax approximation (S. L. Moshier, Cephes Math Library, atan.c), and
the octant is restored by selects, with C's signed zeros (atan2(+-0, -0) = +-pi). Within
2 units in the last place of the C library's on 1e6 random pairs (tests/test_trig.py).
Finite arguments only (atan2(inf, inf) is NaN here, pi/4 in C).
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import overload

# pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_3): n * PIO2_1 is exact for |n| < 2^20
PIO2_1 = 1.57079632673412561417e00
PIO2_2 = 6.07710050650619224932e-11
PIO2_3 = 2.02226624879595063154e-21
TWO_OVER_PI = 6.36619772367581382433e-01
#: |angle| [rad] up to which the error stays below 3e-15 (n < 2^20 quadrants)
MAX_ACCURATE_RAD = 1.6e6

# fdlibm __kernel_sin, __kernel_cos
S1, S2, S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
S4, S5, S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
C1, C2, C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
C4, C5, C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


def _sincos_real(x):
    n = np.floor(x * TWO_OVER_PI + 0.5)
    r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3
    z = r * r
    s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
    c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
    k = np.int64(n)
    odd = np.float64(k & 1)  # exact blend of s and c (a select, without a branch)
    ss = s * (1.0 - odd) + c * odd
    cc = c * (1.0 - odd) + s * odd
    return ss * (1.0 - 2.0 * ((k >> 1) & 1)), cc * (1.0 - 2.0 * (((k + 1) >> 1) & 1))


def sincos(x):
    """(sin x, cos x) of an angle in radians (float: polynomial; complex: np.sin/np.cos)."""
    if isinstance(x, complex):
        return np.sin(x), np.cos(x)
    return _sincos_real(x)


@overload(sincos, inline="always")
def _sincos_overload(x):
    if isinstance(x, types.Complex):
        return lambda x: (np.sin(x), np.cos(x))
    if isinstance(x, (types.Float, types.Integer)):
        return _sincos_real
    return None


#: |angle| [rad] up to which :func:`sincos_small` needs no reduction (fdlibm's kernel interval)
SMALL_ANGLE_RAD = 0.7853981633974483


@njit(cache=True, inline="always")
def sincos_small(d):
    """(sin d, cos d - 1) of a small angle, |d| <= SMALL_ANGLE_RAD [rad]: fdlibm's kernel
    polynomials of :func:`sincos` without the reduction and the quadrant (plain arithmetic:
    complex arguments too). cos d - 1 is returned as it is computed, without the rounding
    of adding 1 (:func:`rotate_trig` adds it last)."""
    z = d * d
    s = d + d * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
    cm1 = -0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
    return s, cm1


@njit(cache=True, inline="always")
def rotate_trig(s, c, d):
    """(sin(a + d), cos(a + d)) from s = sin a, c = cos a and a small angle d (|d| <=
    SMALL_ANGLE_RAD) [rad], by angle addition: sin a + (sin a (cos d - 1) + cos a sin d) and
    cos a + (cos a (cos d - 1) - sin a sin d), the small corrections added last. Within a
    rounding or two of sin and cos of the rounded sum a + d (tests/test_trig.py)."""
    sd, cm1 = sincos_small(d)
    return s + (s * cm1 + c * sd), c + (c * cm1 - s * sd)


@njit(cache=True)
def sincos_array(x: np.ndarray, s_out: np.ndarray, c_out: np.ndarray) -> None:
    """sin and cos of every element of x (1-D) into s_out, c_out (for tests and timing)."""
    for i in range(x.shape[0]):
        s, c = sincos(x[i])
        s_out[i] = s
        c_out[i] = c


@njit(cache=True)
def rotate_trig_array(s, c, d, s_out, c_out):
    """:func:`rotate_trig` of every element of s, c, d (1-D) into s_out, c_out (for tests)."""
    for i in range(d.shape[0]):
        s_out[i], c_out[i] = rotate_trig(s[i], c[i], d[i])


@njit(cache=True)
def sincos_small_array(d, s_out, cm1_out):
    """:func:`sincos_small` of every element of d (1-D) into s_out, cm1_out (for tests)."""
    for i in range(d.shape[0]):
        s_out[i], cm1_out[i] = sincos_small(d[i])


# Cephes atan.c: atan(x) = x + x z P(z) / Q(z), z = x^2, |x| <= 0.66
AP0, AP1, AP2 = -8.750608600031904122785e-01, -1.615753718733365076637e01, -7.500855792314704667340e01
AP3, AP4 = -1.228866684490136173410e02, -6.485021904942025371773e01
AQ0, AQ1, AQ2 = 2.485846490142306297962e01, 1.650270098316988542046e02, 4.328810604912902668951e02
AQ3, AQ4 = 4.853903996359136964868e02, 1.945506571482613964425e02
#: pi/2 - PIO2 (the double nearest pi/2 falls short by this much)
MOREBITS = 6.123233995736765886130e-17
PIO2 = 1.5707963267948966
PIO4 = 0.7853981633974483
PI = 3.141592653589793


@njit(cache=True, inline="always")
def atan2(y, x):
    """The angle [rad] of the point (x, y), in [-pi, pi] (finite float arguments)."""
    ax = abs(x)
    ay = abs(y)
    steep = ay > ax
    mx = ay if steep else ax  # a NaN argument stays NaN below
    mn = ax if steep else ay
    t = mn / mx if mx != 0.0 else 0.0
    big = t > 0.66
    u = (t - 1.0) / (t + 1.0) if big else t
    z = u * u
    p = (((AP0 * z + AP1) * z + AP2) * z + AP3) * z + AP4
    q = ((((z + AQ0) * z + AQ1) * z + AQ2) * z + AQ3) * z + AQ4
    a = u * (z * p / q) + u
    a = (PIO4 + (a + 0.5 * MOREBITS)) if big else a
    a = ((PIO2 - a) + MOREBITS) if steep else a
    a = ((PI - a) + 2.0 * MOREBITS) if np.copysign(1.0, x) < 0.0 else a
    return np.copysign(a, y)


@njit(cache=True, inline="always")
def asin(s):
    """arcsin s [rad] for s in [-1, 1] (NaN outside)."""
    return atan2(s, np.sqrt((1.0 - s) * (1.0 + s)))


@njit(cache=True, error_model="numpy")
def atan2_array(y: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    """atan2 of every pair of y, x (1-D) into out (for tests and timing)."""
    for i in range(x.shape[0]):
        out[i] = atan2(y[i], x[i])


@njit(cache=True, error_model="numpy")
def asin_array(s: np.ndarray, out: np.ndarray) -> None:
    """asin of every element of s (1-D) into out (for tests and timing)."""
    for i in range(s.shape[0]):
        out[i] = asin(s[i])
