"""The elementary functions of elementary.py, compiled by numba, with the same bits.

elementary.py is the one source of each algorithm, as plain Python (no numba there).
This module lets numba compile it: each of elementary's _bits and _from_bits becomes one
LLVM bitcast (a register move: nothing allocated), and every function elementary lists
in PORTABLE gets a numba overload that compiles its own bytecode. The public names (exp,
expm1, log, tanh, sigmoid, sin, cos, atan, atan2, hypot) are elementary's functions made
with `njit(cache=True, inline="always", error_model="numpy")`: inside an njit function
each is inlined in the caller's IR; from Python it is an ordinary compiled call. Its
`.py_func` is elementary's function. The arguments must be float64: a numba caller
passing an integer gets a typing error. numba code (kernel.py, normal.py) imports this
module; plain Python imports elementary.py, which loads no numba.

numba's caches of these functions sit beside elementary.py (their source) and are keyed
on that file only: after changing this file, delete them (the .nbi and .nbc files under
src/, the callers' included, which inline these).
"""

from __future__ import annotations

import functools

from llvmlite import ir
from numba import njit, types
from numba.core.errors import TypingError
from numba.extending import intrinsic, overload

from tdcbim import elementary as _el

# ---------------------------------------------------------------- exact bit moves


@intrinsic
def _bitcast_f2i(typingctx, x):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _bitcast_i2f(typingctx, i):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@overload(_el._bits, inline="always")
def _bits_numba(x):
    if x != types.float64:
        raise TypingError(f"tdcbim.elementary takes float64 arguments, not {x}")
    return lambda x: _bitcast_f2i(x)


@overload(_el._from_bits, inline="always")
def _from_bits_numba(i):
    if not isinstance(i, types.Integer) or i.bitwidth != 64:
        raise TypingError(f"_from_bits takes a 64-bit integer, not {i}")
    return lambda i: _bitcast_i2f(i)


# ---------------------------------------------------------------- the plain functions


def _register(fn):
    """Let numba compile calls to the plain Python function fn (the same bytecode)."""

    @functools.wraps(fn)  # numba checks the typing signature: wraps gives it fn's
    def typer(*args):
        return fn

    overload(fn, jit_options={"error_model": "numpy"})(typer)


for _fn in _el.PORTABLE:
    _register(_fn)

# ---------------------------------------------------------------- the public, compiled names

_jit = njit(cache=True, inline="always", error_model="numpy")

exp = _jit(_el._exp)
expm1 = _jit(_el._expm1)
log = _jit(_el._log)
tanh = _jit(_el._tanh)
sigmoid = _jit(_el._sigmoid)
sin = _jit(_el._sin)
cos = _jit(_el._cos)
atan = _jit(_el._atan)
atan2 = _jit(_el._atan2)
hypot = _jit(_el._hypot)

__all__ = ["exp", "expm1", "log", "tanh", "sigmoid", "sin", "cos", "atan", "atan2", "hypot"]
