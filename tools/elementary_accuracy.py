"""The accuracy of tdcbim.elementary against mpmath, and its speed against math.

    python tools/elementary_accuracy.py [--points N] [--workers 2] [--seed 0]
    python tools/elementary_accuracy.py --speed
    python tools/elementary_accuracy.py --openlibm path/to/libopenlibm.so [--points N]

Each function is evaluated compiled (elementary_jit.py: the bits of elementary.py's
plain Python) on N seeded random points (default 1,000,000), split evenly over its
ranges, and each result is compared with mpmath at 200 bits: the error in ulps is
abs(result - exact) / ulp(exact), where ulp(exact) is the spacing of the doubles at the
exact value (2**-1074 among the subnormals). Prints a markdown table (function, points,
range, max ulp, mean ulp, and the argument of the max). mpmath runs in --workers
processes. --speed instead times numba loops over 10**7 points: each function against
math's (the C library's) in the same loop. --openlibm compares the bits with openlibm's
(https://github.com/JuliaMath/openlibm, built from source: `make`, no -mfma) on the same
points and on every pair of special values: elementary.py is a port, so they are the
same wherever both give a number (sin and cos beyond 0x1.921fbp+20 excepted, NaN here,
and hypot and sigmoid, which openlibm computes otherwise or lacks).
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import sys
import time

import numpy as np

CHUNK = 20_000  # points per mpmath task


# ---------------------------------------------------------------- the ranges


def _signed_loguniform(rng, n, lo, hi):
    """n doubles of magnitude 2**U(lo, hi), random sign."""
    return rng.choice([-1.0, 1.0], n) * np.exp2(rng.uniform(lo, hi, n))


def ranges(rng, n):
    """{function: [(label, args), ...]}: each function's points, n in all, over its ranges;
    args is a tuple of arrays (one per argument)."""

    def split(parts):
        m = n // len(parts)
        return [(label, tuple(np.asarray(a, dtype=np.float64) for a in make(m))) for label, make in parts]

    u = rng.uniform
    pi = math.pi
    return {
        "exp": split(
            [
                ("[-745, 709.78]", lambda m: (u(-745.2, 709.78, m),)),
                ("[-20, 20]", lambda m: (u(-20, 20, m),)),
                ("[-745, -708] (subnormal)", lambda m: (u(-745.13, -708.4, m),)),
                ("±2^[-60, 0]", lambda m: (_signed_loguniform(rng, m, -60, 0),)),
            ]
        ),
        "expm1": split(
            [
                ("[-40, 709.78]", lambda m: (u(-40, 709.78, m),)),
                ("[-2, 2]", lambda m: (u(-2, 2, m),)),
                ("±2^[-60, 0]", lambda m: (_signed_loguniform(rng, m, -60, 0),)),
            ]
        ),
        "log": split(
            [
                ("2^[-1074, 997] (to 1e300)", lambda m: (np.exp2(u(-1074, 997, m)),)),
                ("[0.5, 2]", lambda m: (u(0.5, 2.0, m),)),
                ("1 ± 2^[-50, -10]", lambda m: (1.0 + _signed_loguniform(rng, m, -50, -10),)),
            ]
        ),
        "tanh": split(
            [
                ("[-30, 30]", lambda m: (u(-30, 30, m),)),
                ("[-2, 2]", lambda m: (u(-2, 2, m),)),
                ("±2^[-40, 0]", lambda m: (_signed_loguniform(rng, m, -40, 0),)),
            ]
        ),
        "sin": split(
            [
                ("[-4pi, 4pi]", lambda m: (u(-4 * pi, 4 * pi, m),)),
                ("[-1e5, 1e5]", lambda m: (u(-1e5, 1e5, m),)),
                ("k pi/2 ± 2^[-40, -10], k < 2^20", lambda m: (_near_pio2(rng, m),)),
            ]
        ),
        "cos": split(
            [
                ("[-4pi, 4pi]", lambda m: (u(-4 * pi, 4 * pi, m),)),
                ("[-1e5, 1e5]", lambda m: (u(-1e5, 1e5, m),)),
                ("k pi/2 ± 2^[-40, -10], k < 2^20", lambda m: (_near_pio2(rng, m),)),
            ]
        ),
        "atan": split(
            [
                ("[-4, 4]", lambda m: (u(-4, 4, m),)),
                ("±2^[-30, 70]", lambda m: (_signed_loguniform(rng, m, -30, 70),)),
            ]
        ),
        "atan2": split(
            [
                ("y, x in [-1, 1]", lambda m: (u(-1, 1, m), u(-1, 1, m))),
                (
                    "y, x = ±2^[-80, 80]",
                    lambda m: (_signed_loguniform(rng, m, -80, 80), _signed_loguniform(rng, m, -80, 80)),
                ),
            ]
        ),
        "hypot": split([("x, y in [-1e3, 1e3]", lambda m: (u(-1e3, 1e3, m), u(-1e3, 1e3, m)))]),
        "sigmoid": split(
            [
                ("[-40, 40]", lambda m: (u(-40, 40, m),)),
                ("[-709, 745]", lambda m: (u(-709, 745, m),)),
            ]
        ),
    }


def _near_pio2(rng, m):
    """Points near multiples of pi/2 (where the reduction cancels), below 2^20 pi/2."""
    k = rng.integers(1, 2**20, m).astype(np.float64)
    return k * (math.pi / 2) + _signed_loguniform(rng, m, -40, -10)


# ---------------------------------------------------------------- the errors (in the workers)


def ulp_errors(name, args, got):
    """Errors in ulps of got (one double per point) against mpmath, as a float array."""
    import mpmath

    mp = mpmath.mp
    mp.prec = 200
    if name == "sigmoid":

        def exact(v):
            return 1 / (1 + mpmath.exp(-v))

    else:
        exact = getattr(mpmath, name)
    out = np.empty(len(got))
    for i, y in enumerate(got.tolist()):
        ref = exact(*(mpmath.mpf(a[i]) for a in args))
        out[i] = ulp_error(y, ref)
    return out


def ulp_error(y, ref):
    """abs(y - ref) in ulps of ref (mpmath numbers, or y a float)."""
    import mpmath

    if ref == 0:
        return 0.0 if y == 0 else math.inf
    if math.isinf(y) or math.isnan(y):
        return math.inf  # no range here reaches overflow
    _, e = mpmath.frexp(ref)  # ref = m 2^e, 0.5 <= abs(m) < 1
    return float(abs(mpmath.mpf(y) - ref) * mpmath.mpf(2) ** (53 - max(e, -1021)))


def _task(job):
    name, args, got = job
    return ulp_errors(name, args, got)


# ---------------------------------------------------------------- evaluation


def compiled_loop(f, nargs):
    """A numba loop applying f point by point."""
    from numba import njit

    if nargs == 1:

        @njit
        def loop1(a, out):
            for i in range(a.size):
                out[i] = f(a[i])

        return lambda args, out: loop1(args[0], out)

    @njit
    def loop2(a, b, out):
        for i in range(a.size):
            out[i] = f(a[i], b[i])

    return lambda args, out: loop2(args[0], args[1], out)


def accuracy(points, workers, seed):
    from tdcbim.model import elementary_jit as el

    rng = np.random.default_rng(seed)
    table = ranges(rng, points)
    jobs, where = [], []
    for name, rows in table.items():
        f = getattr(el, name)
        for r, (_label, args) in enumerate(rows):
            got = np.empty(len(args[0]))
            compiled_loop(f, len(args))(args, got)
            for s in range(0, len(got), CHUNK):
                jobs.append((name, tuple(a[s : s + CHUNK] for a in args), got[s : s + CHUNK]))
                where.append((name, r, s))
    errors = {}
    start = time.time()
    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        for done, err in enumerate(pool.imap(_task, jobs, chunksize=1), start=1):
            errors[where[done - 1]] = err
            if done % 10 == 0 or done == len(jobs):
                print(f"  {done}/{len(jobs)} chunks, {time.time() - start:.0f} s", file=sys.stderr, flush=True)
    print("| function | points | range | max ulp | mean ulp | argument of the max |")
    print("|---|---:|---|---:|---:|---|")
    for name, rows in table.items():
        for r, (label, args) in enumerate(rows):
            err = np.concatenate([errors[(name, r, s)] for s in range(0, len(args[0]), CHUNK)])
            i = int(np.argmax(err))
            arg = ", ".join(float(a[i]).hex() for a in args)
            print(f"| {name} | {len(err):,} | {label} | {err.max():.3f} | {err.mean():.3f} | {arg} |")


# ---------------------------------------------------------------- speed


def _c_sigmoid(v):
    return 1.0 / (1.0 + math.exp(-v))


def speed(n=10**7, seed=0, rounds=7):
    """ns per call of each function and of math's, in the same numba loop (a sum)."""
    from numba import njit

    from tdcbim.model import elementary_jit as el

    rng = np.random.default_rng(seed)
    c_sigmoid = njit(_c_sigmoid)
    cases = [
        ("exp [-20, 20]", el.exp, math.exp, rng.uniform(-20, 20, n)),
        ("exp [-5, 5]", el.exp, math.exp, rng.uniform(-5, 5, n)),
        ("sigmoid [-5, 5]", el.sigmoid, c_sigmoid, rng.uniform(-5, 5, n)),
        ("expm1", el.expm1, math.expm1, rng.uniform(-20, 20, n)),
        ("log", el.log, math.log, rng.uniform(1e-3, 1e3, n)),
        ("tanh", el.tanh, math.tanh, rng.uniform(-5, 5, n)),
        ("sin", el.sin, math.sin, rng.uniform(-math.pi, math.pi, n)),
        ("cos", el.cos, math.cos, rng.uniform(-math.pi, math.pi, n)),
        ("atan", el.atan, math.atan, rng.uniform(-10, 10, n)),
    ]

    def summer(f):
        @njit
        def loop(a):
            s = 0.0
            for i in range(a.size):
                s += f(a[i])
            return s

        return loop

    print("| function | elementary ns/call | math ns/call | ratio |")
    print("|---|---:|---:|---:|")
    for name, ours, theirs, xs in cases:
        loops = [summer(f) for f in (ours, theirs)]
        best = [math.inf, math.inf]
        for loop in loops:
            loop(xs[:10])  # compile
        for _ in range(rounds):  # interleaved, the best of each: robust to a busy machine
            for j, loop in enumerate(loops):
                t = time.perf_counter()
                loop(xs)
                best[j] = min(best[j], (time.perf_counter() - t) / n * 1e9)
        print(f"| {name} | {best[0]:.2f} | {best[1]:.2f} | {best[0] / best[1]:.2f} |")


# ---------------------------------------------------------------- against openlibm

SPECIAL = [0.0, -0.0, math.inf, -math.inf, math.nan, 1.0, -1.0, 0.5, -0.5, 2.0, 5e-324, -5e-324, 2.0**-1022]
SPECIAL += [1e-300, -1e-300, 709.78, 709.79, -745.13, -745.14, 1e300, -1e300, math.pi, -math.pi, math.pi / 2]


def versus_openlibm(path, points, seed):
    """Counts the results whose bits differ from openlibm's, function by function."""
    import ctypes
    import os

    from tdcbim.model import elementary_jit as el

    # RTLD_DEEPBIND: openlibm's tanh and atan2 call its own expm1 and atan, not the C library's
    lib = ctypes.CDLL(path, mode=os.RTLD_DEEPBIND | os.RTLD_LOCAL | os.RTLD_NOW)
    table = ranges(np.random.default_rng(seed), points)
    grid = np.array(SPECIAL)
    print("| function | points | bits differ | NaN here, a number there |")
    print("|---|---:|---:|---:|")
    for name in ("exp", "expm1", "log", "tanh", "sin", "cos", "atan", "atan2"):
        nargs = 2 if name == "atan2" else 1
        theirs = getattr(lib, name)
        theirs.restype, theirs.argtypes = ctypes.c_double, [ctypes.c_double] * nargs
        args = [np.concatenate([a[j] for _, a in table[name]]) for j in range(nargs)]
        if nargs == 1:
            args = [np.r_[args[0], grid, -grid]]
        else:
            args = [np.r_[args[0], np.repeat(grid, grid.size)], np.r_[args[1], np.tile(grid, grid.size)]]
        ours, ref = np.empty(len(args[0])), np.empty(len(args[0]))
        compiled_loop(getattr(el, name), nargs)(args, ours)
        compiled_loop(theirs, nargs)(args, ref)
        both_nan = np.isnan(ours) & np.isnan(ref)
        differ = (ours.view(np.int64) != ref.view(np.int64)) & ~both_nan
        ours_nan = np.isnan(ours) & ~np.isnan(ref)
        print(f"| {name} | {len(ours):,} | {int((differ & ~ours_nan).sum())} | {int(ours_nan.sum())} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=1_000_000, help="points per function (default 1,000,000)")
    ap.add_argument("--workers", type=int, default=2, help="mpmath processes (default 2)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--speed", action="store_true", help="time numba loops against math's instead")
    ap.add_argument("--openlibm", metavar="LIB", help="compare the bits with this libopenlibm.so instead")
    a = ap.parse_args(argv)
    if a.speed:
        speed(seed=a.seed)
    elif a.openlibm:
        versus_openlibm(a.openlibm, a.points, a.seed)
    else:
        accuracy(a.points, a.workers, a.seed)


if __name__ == "__main__":
    main()
