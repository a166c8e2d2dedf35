"""Standard normal draws with the same bits on every machine.

NumPy's `Generator.standard_normal` (a ziggurat) calls the C library's `exp` and
`log1p` in its rare branches, and those give other last bits on another CPU or C
library. So the model draws its normals here instead, by Box-Muller on the generator's
uniform doubles (whose bits NumPy fixes: an integer and one exact multiply), with the
project's own log, sqrt, sin and cos (elementary.py, compiled by elementary_jit.py):

    u1 = 1 - U,  u2 = U'           two uniforms per pair; u1 in (0, 1] keeps log finite
    r  = sqrt(-2 log u1)
    z  = r cos(2 pi u2),  z' = r sin(2 pi u2)

Every call takes exactly ceil(n / 2) pairs of uniforms from the generator, in order, so
a caller that splits its draws into blocks of even size draws the same numbers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tdcbim.model import elementary_jit as el

TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def _box_muller(u: np.ndarray, out: np.ndarray) -> None:
    """Pairs of uniforms u (m, 2) into 2m normals, pair by pair, into out (2m,)."""
    for i in range(u.shape[0]):
        r = math.sqrt(0.0 - 2.0 * el.log(1.0 - u[i, 0]))
        t = TWO_PI * u[i, 1]
        out[2 * i] = r * el.cos(t)
        out[2 * i + 1] = r * el.sin(t)


def standard_normal(rng: np.random.Generator, shape) -> np.ndarray:
    """An array of `shape` of N(0, 1) draws, filled in C order, from ceil(n / 2) pairs of
    rng's uniforms (the odd one's second normal is dropped)."""
    shape = (shape,) if isinstance(shape, int | np.integer) else tuple(shape)
    n = math.prod(shape)
    u = rng.random((-(-n // 2), 2))
    out = np.empty(2 * u.shape[0])
    _box_muller(u, out)
    return out[:n].reshape(shape)
