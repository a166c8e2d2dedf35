"""Sums in one fixed order: the reference's dot products, as the kernel computes them.

NumPy's `@` hands a dot product to BLAS, whose order of additions (and use of FMA)
depends on the CPU core type; NumPy's own sums are pairwise. Here every sum starts at
+0.0 and adds w_j x_j for j = 0, 1, ... in Python floats (IEEE doubles, one rounding per
operation). The kernel's _dot adds the same products over the non-zero inputs only, in
the same order: the same bits, since adding w * 0.0 = +-0.0 to a sum changes nothing.
"""

from __future__ import annotations

import numpy as np


def total(v: np.ndarray) -> float:
    """v_0 + v_1 + ..., left to right from +0.0 (not the built-in sum: since Python 3.12 it
    compensates float rounding)."""
    s = 0.0
    for vj in v.tolist():
        s += vj
    return s


def dot(w: np.ndarray, x: np.ndarray) -> float:
    """w . x, summed left to right from +0.0."""
    s = 0.0
    for wj, xj in zip(w.tolist(), x.tolist(), strict=True):
        s += wj * xj
    return s


def matvec(W: np.ndarray, x: np.ndarray) -> np.ndarray:
    """W x, row by row with `dot`."""
    return np.array([dot(row, x) for row in W])
