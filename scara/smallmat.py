"""Small dense linear algebra for compiled loops (numba, no allocation).

Hand-written 3x3 and 4x4 solves: inside a loop of 30 000 steps, ``np.linalg.solve`` on tiny
matrices costs far more in call overhead than the arithmetic. Like :mod:`scara.compiled`, these
check nothing about their arguments (shapes, dtypes, finiteness): callers pass float64 arrays of
the documented shapes.
"""

import numpy as np
from numba import njit

from . import _numba_cache  # chooses numba's cache folder (before anything compiles)

__all__ = ["solve_spd4", "solve_spd3", "solve4"]

_jit = njit(cache=_numba_cache.ENABLED, error_model="numpy")


@_jit
def solve_spd4(A, b, x):
    """Solve ``A x = b`` for a symmetric positive-definite ``A`` (4, 4) by Cholesky, into ``x`` (4,).

    Returns ``False`` (and leaves ``x`` undefined) if ``A`` is not positive definite.

    Parameters
    ----------
    A : (4, 4) ndarray
        Symmetric positive-definite matrix (only its lower triangle is read).
    b : (4,) ndarray
        Right-hand side.
    x : (4,) ndarray
        Output: the solution, written in place.

    Returns
    -------
    bool
        True when ``A`` is positive definite and ``x`` holds the solution.
    """
    L00 = A[0, 0]
    if not L00 > 0.0:
        return False
    L00 = np.sqrt(L00)
    L10 = A[1, 0] / L00
    L20 = A[2, 0] / L00
    L30 = A[3, 0] / L00
    d = A[1, 1] - L10 * L10
    if not d > 0.0:
        return False
    L11 = np.sqrt(d)
    L21 = (A[2, 1] - L20 * L10) / L11
    L31 = (A[3, 1] - L30 * L10) / L11
    d = A[2, 2] - L20 * L20 - L21 * L21
    if not d > 0.0:
        return False
    L22 = np.sqrt(d)
    L32 = (A[3, 2] - L30 * L20 - L31 * L21) / L22
    d = A[3, 3] - L30 * L30 - L31 * L31 - L32 * L32
    if not d > 0.0:
        return False
    L33 = np.sqrt(d)
    y0 = b[0] / L00
    y1 = (b[1] - L10 * y0) / L11
    y2 = (b[2] - L20 * y0 - L21 * y1) / L22
    y3 = (b[3] - L30 * y0 - L31 * y1 - L32 * y2) / L33
    x[3] = y3 / L33
    x[2] = (y2 - L32 * x[3]) / L22
    x[1] = (y1 - L21 * x[2] - L31 * x[3]) / L11
    x[0] = (y0 - L10 * x[1] - L20 * x[2] - L30 * x[3]) / L00
    return True


@_jit
def solve_spd3(A, b, x):
    """Solve ``A x = b`` for a symmetric positive-definite ``A`` (3, 3) by Cholesky, into ``x`` (3,).

    Returns ``False`` if ``A`` is not positive definite.

    Parameters
    ----------
    A : (3, 3) ndarray
        Symmetric positive-definite matrix (only its lower triangle is read).
    b : (3,) ndarray
        Right-hand side.
    x : (3,) ndarray
        Output: the solution, written in place.

    Returns
    -------
    bool
        True when ``A`` is positive definite and ``x`` holds the solution.
    """
    L00 = A[0, 0]
    if not L00 > 0.0:
        return False
    L00 = np.sqrt(L00)
    L10 = A[1, 0] / L00
    L20 = A[2, 0] / L00
    d = A[1, 1] - L10 * L10
    if not d > 0.0:
        return False
    L11 = np.sqrt(d)
    L21 = (A[2, 1] - L20 * L10) / L11
    d = A[2, 2] - L20 * L20 - L21 * L21
    if not d > 0.0:
        return False
    L22 = np.sqrt(d)
    y0 = b[0] / L00
    y1 = (b[1] - L10 * y0) / L11
    y2 = (b[2] - L20 * y0 - L21 * y1) / L22
    x[2] = y2 / L22
    x[1] = (y1 - L21 * x[2]) / L11
    x[0] = (y0 - L10 * x[1] - L20 * x[2]) / L00
    return True


@_jit
def solve4(A, b, x, work, rcond):
    """Solve ``A x = b`` for a general ``A`` (4, 4) by Gaussian elimination with partial pivoting.

    Parameters
    ----------
    A : (4, 4) array, not modified
    b : (4,) array, not modified
    x : (4,) array, output
    work : (4, 5) array, overwritten
    rcond : float
        The solve fails when a pivot falls below ``rcond`` times the largest entry of ``A``.

    Returns
    -------
    bool
        ``False`` if ``A`` is singular to that tolerance.
    """
    scale = 0.0
    for i in range(4):
        for j in range(4):
            work[i, j] = A[i, j]
            if abs(A[i, j]) > scale:
                scale = abs(A[i, j])
        work[i, 4] = b[i]
    if scale == 0.0:
        return False
    for c in range(4):
        p = c
        for r in range(c + 1, 4):
            if abs(work[r, c]) > abs(work[p, c]):
                p = r
        if abs(work[p, c]) <= rcond * scale:
            return False
        if p != c:
            for j in range(c, 5):
                tmp = work[c, j]
                work[c, j] = work[p, j]
                work[p, j] = tmp
        for r in range(c + 1, 4):
            f = work[r, c] / work[c, c]
            for j in range(c, 5):
                work[r, j] -= f * work[c, j]
    for i in range(3, -1, -1):
        s = work[i, 4]
        for j in range(i + 1, 4):
            s -= work[i, j] * x[j]
        x[i] = s / work[i, i]
    return True
