"""The portable elementary functions (tdcbim/elementary.py, plain Python, and
model/elementary_jit.py, the same compiled): accurate against mpmath, the special values
of C99 Annex F, the same bits compiled and as plain Python, and the same bits as recorded
here (the golden bits, which pin them across machines)."""

import ast
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from tdcbim import elementary as el
from tdcbim.model import elementary_jit as jit

UNARY = ("exp", "expm1", "log", "tanh", "sin", "cos", "atan", "sigmoid")
BINARY = ("atan2", "hypot")

# Max error in ulps each must keep: fdlibm's < 1 ulp where it claims it; tanh (via expm1),
# atan2 (the rounded y/x), hypot (written out) and sigmoid (three roundings) measure
# 2.13, 1.43, 1.18 and 2.40 on 10**6 points (tools/elementary_accuracy.py).
BOUND = {"tanh": 2.5, "atan2": 2.0, "hypot": 1.5, "sigmoid": 3.0}


def _signed_loguniform(rng, n, lo, hi):
    return rng.choice([-1.0, 1.0], n) * np.exp2(rng.uniform(lo, hi, n))


def _points(name, n, seed=0):
    """n seeded points (a tuple of arrays, one per argument) over name's ranges."""
    rng = np.random.default_rng(seed)
    h = n // 2
    u = rng.uniform
    if name == "exp":
        a = np.r_[u(-745.1, 709.7, h), u(-20, 20, n - h)]
    elif name == "expm1":
        a = np.r_[u(-40, 709.7, h), _signed_loguniform(rng, n - h, -60, 1)]
    elif name == "log":
        a = np.r_[np.exp2(u(-1074, 1023, h)), 1.0 + _signed_loguniform(rng, n - h, -50, -1)]
    elif name == "tanh":
        a = np.r_[u(-30, 30, h), _signed_loguniform(rng, n - h, -40, 1)]
    elif name in ("sin", "cos"):
        a = np.r_[u(-4 * math.pi, 4 * math.pi, h), u(-1e5, 1e5, n - h)]
    elif name == "atan":
        a = np.r_[u(-4, 4, h), _signed_loguniform(rng, n - h, -30, 70)]
    elif name == "sigmoid":
        a = u(-40, 40, n)
    elif name == "atan2":
        return (_signed_loguniform(rng, n, -80, 80), _signed_loguniform(rng, n, -80, 80))
    else:  # hypot
        return (u(-1e3, 1e3, n), u(-1e3, 1e3, n))
    return (a,)


def _ulps(y, exact):
    """abs(y - exact) in ulps of exact (an mpmath number)."""
    import mpmath

    if exact == 0:
        return 0.0 if y == 0 else math.inf
    _, e = mpmath.frexp(exact)
    return float(abs(mpmath.mpf(y) - exact) * mpmath.mpf(2) ** (53 - max(e, -1021)))


def _exact(name):
    import mpmath

    if name == "sigmoid":
        return lambda v: 1 / (1 + mpmath.exp(-v))
    return getattr(mpmath, name)


def _bits(values):
    return np.asarray(values, dtype=np.float64).view(np.int64)


# ---------------------------------------------------------------- accuracy


@pytest.mark.parametrize("name", UNARY + BINARY)
def test_each_function_is_within_its_ulp_bound_of_mpmath(name):
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.prec = 200
    f, exact = getattr(jit, name), _exact(name)
    args = _points(name, 2000, seed=1)
    worst = max(_ulps(f(*x), exact(*map(mpmath.mpf, x))) for x in zip(*(a.tolist() for a in args)))
    assert worst < BOUND.get(name, 1.0), worst


# ---------------------------------------------------------------- special values

# each test runs on the plain functions (elementary) and the compiled ones (elementary_jit)
BOTH = pytest.mark.parametrize("m", [el, jit], ids=["plain", "compiled"])


@BOTH
def test_exp_special_values(m):
    assert m.exp(0.0) == 1.0 and m.exp(-0.0) == 1.0
    assert m.exp(-math.inf) == 0.0
    assert m.exp(math.inf) == math.inf
    assert math.isnan(m.exp(math.nan))
    assert m.exp(709.8) == math.inf
    assert m.exp(-746.0) == 0.0
    assert m.exp(1.0) == float.fromhex("0x1.5bf0a8b145769p+1")  # e, correctly rounded
    assert 0.0 < m.exp(-745.0) <= 5e-324  # the least subnormal


@BOTH
def test_exp_is_monotone_through_the_subnormals(m):
    x = np.linspace(-745.2, -707.0, 20001)
    y = np.array([m.exp(v) for v in x.tolist()])
    assert (np.diff(y) >= 0).all()
    assert y[0] == 0.0 and y[-1] > 2.0**-1022


@BOTH
def test_expm1_special_values(m):
    assert m.expm1(0.0) == 0.0 and math.copysign(1.0, m.expm1(-0.0)) == -1.0
    assert m.expm1(-math.inf) == -1.0 and m.expm1(-50.0) == -1.0
    assert m.expm1(math.inf) == math.inf and m.expm1(709.8) == math.inf
    assert math.isnan(m.expm1(math.nan))
    assert m.expm1(1e-300) == 1e-300


@BOTH
def test_log_special_values(m):
    assert m.log(1.0) == 0.0 and math.copysign(1.0, m.log(1.0)) == 1.0
    assert m.log(0.0) == -math.inf and m.log(-0.0) == -math.inf
    assert math.isnan(m.log(-1.0)) and math.isnan(m.log(-math.inf)) and math.isnan(m.log(math.nan))
    assert m.log(math.inf) == math.inf
    assert m.log(2.0) == float.fromhex("0x1.62e42fefa39efp-1")  # ln 2, correctly rounded
    assert m.log(5e-324) == float.fromhex("-0x1.74385446d71c3p+9")  # the least subnormal


@BOTH
def test_tanh_special_values_and_odd_symmetry(m):
    assert m.tanh(math.inf) == 1.0 and m.tanh(-math.inf) == -1.0
    assert math.copysign(1.0, m.tanh(-0.0)) == -1.0 and m.tanh(0.0) == 0.0
    assert math.isnan(m.tanh(math.nan))
    assert m.tanh(22.0) == 1.0 and m.tanh(1e-30) == 1e-30
    (x,) = _points("tanh", 2000)
    assert (_bits([m.tanh(-v) for v in x.tolist()]) == _bits([-m.tanh(v) for v in x.tolist()])).all()


@BOTH
def test_sin_cos_symmetry_and_special_values(m):
    (x,) = _points("sin", 2000)
    xs = x.tolist()
    assert (_bits([m.sin(-v) for v in xs]) == _bits([-m.sin(v) for v in xs])).all()
    assert (_bits([m.cos(-v) for v in xs]) == _bits([m.cos(v) for v in xs])).all()
    assert m.sin(0.0) == 0.0 and math.copysign(1.0, m.sin(-0.0)) == -1.0 and m.cos(-0.0) == 1.0
    edge = float.fromhex("0x1.921fbp+20")  # 1647099.0, fdlibm's medium bound, just under 2^20 pi/2
    for v in (math.inf, -math.inf, math.nan, edge, -edge, -1e300):  # NaN from the bound on
        assert math.isnan(m.sin(v)) and math.isnan(m.cos(v))
    near = math.nextafter(edge, 0.0)  # just inside: accurate
    assert abs(m.sin(near) - math.sin(near)) <= 2e-16 and abs(m.cos(near) - math.cos(near)) <= 2e-16


@BOTH
def test_atan2_quadrants_and_signed_zeros_as_c99_annex_f(m):
    pi, inf = math.pi, math.inf
    cases = [
        (0.0, 0.0, 0.0),
        (-0.0, 0.0, -0.0),
        (0.0, -0.0, pi),
        (-0.0, -0.0, -pi),
        (0.0, -1.0, pi),
        (-0.0, -1.0, -pi),
        (0.0, 1.0, 0.0),
        (-0.0, 1.0, -0.0),
        (-1.0, 0.0, -pi / 2),
        (-1.0, -0.0, -pi / 2),
        (1.0, 0.0, pi / 2),
        (1.0, -0.0, pi / 2),
        (1.0, -inf, pi),
        (-1.0, -inf, -pi),
        (1.0, inf, 0.0),
        (-1.0, inf, -0.0),
        (inf, 1.0, pi / 2),
        (-inf, -1.0, -pi / 2),
        (inf, -inf, 3 * pi / 4),
        (-inf, -inf, -3 * pi / 4),
        (inf, inf, pi / 4),
        (-inf, inf, -pi / 4),
        (1.0, 1.0, pi / 4),
        (1.0, -1.0, 3 * pi / 4),
        (-1.0, -1.0, -3 * pi / 4),
        (-1.0, 1.0, -pi / 4),
    ]
    got = [m.atan2(y, x) for y, x, _ in cases]
    assert (_bits(got) == _bits([z for _, _, z in cases])).all(), got
    assert math.isnan(m.atan2(math.nan, 1.0)) and math.isnan(m.atan2(1.0, math.nan))
    y, x = _points("atan2", 2000)
    for a, b in zip(y.tolist(), x.tolist()):  # the quadrant of (x, y)
        z = m.atan2(a, b)
        assert (z > 0) == (a > 0) and (abs(z) >= pi / 2 if b < 0 else abs(z) <= pi / 2) and abs(z) <= pi


@BOTH
def test_sigmoid_and_hypot_are_their_formulas(m):
    (v,) = _points("sigmoid", 200)
    for a in v.tolist():
        assert m.sigmoid(a) == 1.0 / (1.0 + m.exp(-a))
    assert m.sigmoid(-800.0) == 0.0 and m.sigmoid(800.0) == 1.0 and m.sigmoid(0.0) == 0.5
    assert m.hypot(3.0, 4.0) == 5.0 and m.hypot(-0.0, 0.0) == 0.0


# ---------------------------------------------------------------- the same bits, compiled and not


@pytest.mark.parametrize("name", UNARY + BINARY)
def test_compiled_and_plain_python_give_the_same_bits(name):
    f = getattr(jit, name)
    assert f.py_func is getattr(el, name)  # one source
    args = [a.tolist() for a in _points(name, 20000, seed=2)]
    compiled = [f(*x) for x in zip(*args)]
    plain = [getattr(el, name)(*x) for x in zip(*args)]
    assert (_bits(compiled) == _bits(plain)).all()


@njit(error_model="numpy")
def _inlined(x, out):
    for i in range(x.size):
        out[i, 0] = jit.tanh(x[i])  # which calls expm1
        out[i, 1] = jit.sin(x[i])  # which reduces by pi/2 (a tuple)


def test_inlined_in_a_loop_gives_the_same_bits_as_a_call():
    """The public names inlined in a caller's loop give the bits of a call from Python
    (two of them: each one inlined adds about a second of compiling)."""
    x = np.random.default_rng(3).uniform(-30, 30, 5000)
    out = np.empty((x.size, 2))
    _inlined(x, out)
    called = np.array([[jit.tanh(a), jit.sin(a)] for a in x.tolist()])
    assert (_bits(called) == out.view(np.int64)).all()


def test_a_numba_caller_passing_an_integer_is_refused():
    with pytest.raises(TypingError, match="float64"):
        njit(lambda n: jit.exp(n))(1)


def test_the_module_calls_no_c_library_math_but_sqrt():
    """Its code (not its docstrings) uses math.sqrt only, and no numpy, numba or llvmlite."""
    tree = ast.parse(Path(el.__file__).read_text())
    used = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and getattr(n.value, "id", "") == "math"}
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    imported |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert used == {"sqrt"}
    assert imported == {"__future__", "math", "struct"}, imported


def test_the_plain_modules_load_no_numba():
    """elementary.py, and the plain modules built on it (the oracle, which the Snakefile
    imports), import no numba; elementary_jit.py registers every function it lists."""
    code = "import sys, tdcbim.model.oracle, tdcbim.model.arena; print(sorted({'numba', 'llvmlite'} & {*sys.modules}))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == "[]\n", out.stdout + out.stderr
    assert len(el.PORTABLE) == len({*el.PORTABLE}) and {getattr(el, n) for n in el.__all__} <= {*el.PORTABLE}


def test_each_constant_is_the_decimal_fdlibm_prints_beside_its_hex_words():
    """The constants are built from fdlibm's hex words; the decimal beside each (fdlibm's
    literal) rounds to the same double."""
    pattern = re.compile(r"^(\w+) = _words\((0x[0-9A-F]+), (0x[0-9A-F]+)\)  # (-?[0-9.]+[eE][-+][0-9]+)", re.M)
    found = pattern.findall(Path(el.__file__).read_text())
    assert len(found) >= 60
    for name, _, _, decimal in found:
        assert getattr(el, name) == float(decimal), name


# ---------------------------------------------------------------- golden bits

# (argument(s), result) as hex, computed once by elementary.py and checked against mpmath
# (the ulps beside each): any machine must give these very bits.
GOLDEN = {
    "exp": [
        ("0x1.0000000000000p+0", "0x1.5bf0a8b145769p+1"),  # 1.0 -> 2.718281828459045, 0.33 ulp
        ("-0x1.0000000000000p+0", "0x1.78b56362cef38p-2"),  # -1.0 -> 0.36787944117144233, 0.22 ulp
        ("0x1.0000000000000p-1", "0x1.a61298e1e069cp+0"),  # 0.5 -> 1.6487212707001282, 0.21 ulp
        ("0x1.b7cdfd9d7bdbbp-34", "0x1.000000006df38p+0"),  # 1e-10 -> 1.0000000001, 0.04 ulp
        ("-0x1.e000000000000p+1", "0x1.81509354f0d2ap-6"),  # -3.75 -> 0.02351774585600911, 0.63 ulp
        ("0x1.4000000000000p+3", "0x1.5829dcf950560p+14"),  # 10.0 -> 22026.465794806718, 0.38 ulp
        ("0x1.9200000000000p+6", "0x1.fcc37a76f9e76p+144"),  # 100.5 -> 4.4319559098458955e+43, 0.12 ulp
        ("0x1.62d999999999ap+9", "0x1.d75ae7a50ee14p+1023"),  # 709.7 -> 1.6549840276802644e+308, 0.21 ulp
        ("-0x1.6240000000000p+9", "0x0.e6cf6d08897acp-1022"),  # -708.5 -> 2.006132305331306e-308, 0.31 ulp
        ("-0x1.7200000000000p+9", "0x0.0000000000055p-1022"),  # -740.0 -> 4.2e-322, 0.22 ulp
        ("-0x1.62d0e56041893p-2", "0x1.6a10b883d5676p-1"),  # -0.3465 -> 0.7071588192872713, 0.25 ulp
    ],
    "expm1": [
        ("0x1.b7cdfd9d7bdbbp-34", "0x1.b7cdfd9dda4e3p-34"),  # 1e-10 -> 1.00000000005e-10, 0.26 ulp
        ("-0x1.b7cdfd9d7bdbbp-34", "-0x1.b7cdfd9d1d693p-34"),  # -1e-10 -> -9.999999999500001e-11, 0.26 ulp
        ("0x1.999999999999ap-4", "0x1.aec7b35a00d3ap-4"),  # 0.1 -> 0.10517091807564763, 0.13 ulp
        ("-0x1.999999999999ap-4", "-0x1.85c933156a62cp-4"),  # -0.1 -> -0.09516258196404043, 0.36 ulp
        ("0x1.0000000000000p-1", "0x1.4c2531c3c0d38p-1"),  # 0.5 -> 0.6487212707001282, 0.43 ulp
        ("-0x1.8000000000000p-1", "-0x1.0e25f8a081941p-1"),  # -0.75 -> -0.5276334472589853, 0.16 ulp
        ("0x1.4000000000000p+0", "0x1.3ec38edb0faf0p+1"),  # 1.25 -> 2.4903429574618414, 0.10 ulp
        ("0x1.4000000000000p+2", "0x1.26d389970338fp+7"),  # 5.0 -> 147.4131591025766, 0.12 ulp
        ("0x1.e000000000000p+4", "0x1.370470aec26edp+43"),  # 30.0 -> 10686474581523.463, 0.38 ulp
        ("-0x1.4000000000000p+4", "-0x1.ffffffee4b79bp-1"),  # -20.0 -> -0.9999999979388464, 0.37 ulp
        ("0x1.5e00000000000p+9", "0x1.d945df4f8ec8ep+1009"),  # 700.0 -> 1.0142320547350045e+304, 0.14 ulp
    ],
    "log": [
        ("0x1.0000000000000p-1", "-0x1.62e42fefa39efp-1"),  # 0.5 -> -0.6931471805599453, 0.21 ulp
        ("0x1.0000000000000p+1", "0x1.62e42fefa39efp-1"),  # 2.0 -> 0.6931471805599453, 0.21 ulp
        ("0x1.4000000000000p+3", "0x1.26bb1bbb55516p+1"),  # 10.0 -> 2.302585092994046, 0.49 ulp
        ("0x1.56e1fc2f8f359p-997", "-0x1.5963447f87fb5p+9"),  # 1e-300 -> -690.7755278982137, 0.21 ulp
        ("0x1.000001ad7f29bp+0", "0x1.ad7f2847b6492p-24"),  # 1.0000001 -> 9.999999505838704e-08, 0.12 ulp
        ("0x1.fffffca501acbp-1", "-0x1.ad7f2b1049b9fp-24"),  # 0.9999999 -> -1.0000000494736474e-07, 0.42 ulp
        ("0x1.7e43c8800759cp+996", "0x1.5963447f87fb5p+9"),  # 1e+300 -> 690.7755278982137, 0.21 ulp
        ("0x0.0000000000001p-1022", "-0x1.74385446d71c3p+9"),  # 5e-324 -> -744.4400719213812, 0.39 ulp
        ("0x1.8000000000000p+1", "0x1.193ea7aad030ap+0"),  # 3.0 -> 1.0986122886681096, 0.59 ulp
        ("0x1.999999999999ap-4", "-0x1.26bb1bbb55515p+1"),  # 0.1 -> -2.3025850929940455, 0.39 ulp
    ],
    "tanh": [
        ("0x1.b7cdfd9d7bdbbp-34", "0x1.b7cdfd9d7bdbbp-34"),  # 1e-10 -> 1e-10, 0.00 ulp
        ("0x1.999999999999ap-4", "0x1.983d7795f413ap-4"),  # 0.1 -> 0.09966799462495582, 0.26 ulp
        ("-0x1.3333333333333p-2", "-0x1.2a4dda7d914fap-2"),  # -0.3 -> -0.2913126124515909, 0.12 ulp
        ("0x1.0000000000000p-1", "0x1.d9353d7568af3p-2"),  # 0.5 -> 0.46211715726000974, 0.39 ulp
        ("0x1.ccccccccccccdp-1", "0x1.6ebe982d6605dp-1"),  # 0.9 -> 0.7162978701990245, 0.32 ulp
        ("0x1.0000000000000p+0", "0x1.85efab514f394p-1"),  # 1.0 -> 0.7615941559557649, 0.33 ulp
        ("-0x1.8000000000000p+0", "-0x1.cf6f9786df577p-1"),  # -1.5 -> -0.9051482536448664, 0.38 ulp
        ("0x1.8000000000000p+1", "0x1.fd77d111a0b00p-1"),  # 3.0 -> 0.9950547536867305, 0.12 ulp
        ("0x1.4000000000000p+3", "0x1.ffffffdc96f35p-1"),  # 10.0 -> 0.9999999958776927, 0.33 ulp
        ("0x1.5e66666666666p+4", "0x1.0000000000000p+0"),  # 21.9 -> 1.0, 0.00 ulp
    ],
    "sin": [
        ("0x1.999999999999ap-4", "0x1.98eaecb8bcb2cp-4"),  # 0.1 -> 0.09983341664682815, 0.22 ulp
        ("-0x1.0000000000000p-1", "-0x1.eaee8744b05f0p-2"),  # -0.5 -> -0.479425538604203, 0.09 ulp
        ("0x1.0000000000000p+0", "0x1.aed548f090ceep-1"),  # 1.0 -> 0.8414709848078965, 0.02 ulp
        ("0x1.0000000000000p+1", "0x1.d18f6ead1b446p-1"),  # 2.0 -> 0.9092974268256817, 0.13 ulp
        ("0x1.8000000000000p+1", "0x1.210386db6d55bp-3"),  # 3.0 -> 0.1411200080598672, 0.31 ulp
        ("-0x1.921f9f01b866ep+1", "-0x1.6428a6aa44cd0p-19"),  # -3.14159 -> -2.65358979335273e-06, 0.29 ulp
        ("0x1.4000000000000p+3", "-0x1.1689ef5f34f52p-1"),  # 10.0 -> -0.5440211108893698, 0.35 ulp
        ("0x1.9000000000000p+6", "-0x1.03425b78c4db8p-1"),  # 100.0 -> -0.5063656411097588, 0.03 ulp
        ("0x1.81cd6c8b43958p+13", "-0x1.687d5890974a5p-1"),  # 12345.678 -> -0.7040813137533816, 0.18 ulp
        ("0x1.e848000000000p+19", "-0x1.6664b2568d867p-2"),  # 1000000.0 -> -0.34999350217129294, 0.29 ulp
    ],
    "cos": [
        ("0x1.999999999999ap-4", "0x1.fd712f9a817c1p-1"),  # 0.1 -> 0.9950041652780258, 0.50 ulp
        ("-0x1.0000000000000p-1", "0x1.c1528065b7d50p-1"),  # -0.5 -> 0.8775825618903728, 0.38 ulp
        ("0x1.0000000000000p+0", "0x1.14a280fb5068cp-1"),  # 1.0 -> 0.5403023058681398, 0.43 ulp
        ("0x1.0000000000000p+1", "-0x1.aa22657537205p-2"),  # 2.0 -> -0.4161468365471424, 0.36 ulp
        ("0x1.8000000000000p+1", "-0x1.fae04be85e5d2p-1"),  # 3.0 -> -0.9899924966004454, 0.38 ulp
        ("-0x1.921f9f01b866ep+1", "-0x1.fffffffff8420p-1"),  # -3.14159 -> -0.9999999999964793, 0.27 ulp
        ("0x1.4000000000000p+3", "-0x1.ad9ac890c6b1fp-1"),  # 10.0 -> -0.8390715290764524, 0.13 ulp
        ("0x1.9000000000000p+6", "0x1.b981dbf665fdfp-1"),  # 100.0 -> 0.8623188722876839, 0.39 ulp
        ("0x1.81cd6c8b43958p+13", "0x1.6b94c3bbe24b8p-1"),  # 12345.678 -> 0.7101193587160628, 0.22 ulp
        ("0x1.e848000000000p+19", "0x1.df9df9906d32cp-1"),  # 1000000.0 -> 0.9367521275331447, 0.42 ulp
    ],
    "atan": [
        ("0x1.999999999999ap-4", "0x1.983e282e2cc4dp-4"),  # 0.1 -> 0.09966865249116204, 0.37 ulp
        ("-0x1.999999999999ap-2", "-0x1.85a376b677dc0p-2"),  # -0.4 -> -0.3805063771123649, 0.06 ulp
        ("0x1.0000000000000p-1", "0x1.dac670561bb4fp-2"),  # 0.5 -> 0.4636476090008061, 0.41 ulp
        ("0x1.ccccccccccccdp-1", "0x1.77338a80603bep-1"),  # 0.9 -> 0.7328151017865066, 0.48 ulp
        ("0x1.0000000000000p+0", "0x1.921fb54442d18p-1"),  # 1.0 -> 0.7853981633974483, 0.28 ulp
        ("-0x1.3333333333333p+0", "-0x1.c08aae496efa6p-1"),  # -1.2 -> -0.8760580505981934, 0.10 ulp
        ("0x1.0000000000000p+1", "0x1.1b6e192ebbe44p+0"),  # 2.0 -> 1.1071487177940904, 0.42 ulp
        ("0x1.4000000000000p+2", "0x1.5f97315254857p+0"),  # 5.0 -> 1.373400766945016, 0.15 ulp
        ("0x1.2a05f20000000p+33", "0x1.921fb543d4de0p+0"),  # 10000000000.0 -> 1.5707963266948965, 0.31 ulp
        ("-0x1.93e5939a08ceap+99", "-0x1.921fb54442d18p+0"),  # -1e+30 -> -1.5707963267948966, 0.28 ulp
    ],
    "sigmoid": [
        ("0x0.0p+0", "0x1.0000000000000p-1"),  # 0.0 -> 0.5, 0.00 ulp
        ("0x1.0000000000000p-1", "0x1.3eb2fd4d34391p-1"),  # 0.5 -> 0.6224593312018546, 0.26 ulp
        ("-0x1.0000000000000p-1", "0x1.829a0565978dep-2"),  # -0.5 -> 0.3775406687981454, 0.51 ulp
        ("0x1.0000000000000p+1", "0x1.c2f7d5a8a79c9p-1"),  # 2.0 -> 0.8807970779778823, 1.17 ulp
        ("-0x1.8000000000000p+1", "0x1.848343c905445p-5"),  # -3.0 -> 0.04742587317756678, 0.03 ulp
        ("0x1.4000000000000p+3", "0x1.fffa0cb346f89p-1"),  # 10.0 -> 0.9999546021312976, 0.40 ulp
        ("-0x1.4000000000000p+4", "0x1.1b4865556b5d5p-29"),  # -20.0 -> 2.0611536181902037e-09, 0.38 ulp
        ("0x1.4000000000000p+5", "0x1.0000000000000p+0"),  # 40.0 -> 1.0, 0.04 ulp
        ("-0x1.9000000000000p+6", "0x1.a8c1f14e2af5cp-145"),  # -100.0 -> 3.7200759760208356e-44, 0.68 ulp
        ("0x1.5e00000000000p+9", "0x1.0000000000000p+0"),  # 700.0 -> 1.0, 0.00 ulp
    ],
    "atan2": [
        (
            "0x1.0000000000000p+0",
            "0x1.0000000000000p+0",
            "0x1.921fb54442d18p-1",
        ),  # (1.0, 1.0) -> 0.7853981633974483, 0.28 ulp
        (
            "0x1.0000000000000p+0",
            "-0x1.0000000000000p+0",
            "0x1.2d97c7f3321d2p+1",
        ),  # (1.0, -1.0) -> 2.356194490192345, 0.21 ulp
        (
            "-0x1.0000000000000p+0",
            "-0x1.0000000000000p+0",
            "-0x1.2d97c7f3321d2p+1",
        ),  # (-1.0, -1.0) -> -2.356194490192345, 0.21 ulp
        (
            "-0x1.0000000000000p-1",
            "0x1.0000000000000p+1",
            "-0x1.f5b75f92c80ddp-3",
        ),  # (-0.5, 2.0) -> -0.24497866312686414, 0.39 ulp
        (
            "0x1.8000000000000p+1",
            "-0x1.0000000000000p-2",
            "0x1.a76873ac2bc7dp+0",
        ),  # (3.0, -0.25) -> 1.653937558683338, 0.80 ulp
        ("0x1.79ca10c924223p-67", "0x1.0000000000000p+0", "0x1.79ca10c924223p-67"),  # (1e-20, 1.0) -> 1e-20, 0.00 ulp
        (
            "0x1.5af1d78b58c40p+66",
            "-0x1.0000000000000p+0",
            "0x1.921fb54442d18p+0",
        ),  # (1e+20, -1.0) -> 1.5707963267948966, 0.28 ulp
        (
            "0x1.6666666666666p-1",
            "0x1.3333333333333p-2",
            "0x1.2a78b84fbf5fcp+0",
        ),  # (0.7, 0.3) -> 1.1659045405098132, 0.02 ulp
        (
            "-0x1.4000000000000p+1",
            "-0x1.e000000000000p+2",
            "-0x1.68f095fdf593cp+1",
        ),  # (-2.5, -7.5) -> -2.819842099193151, 0.13 ulp
        (
            "0x1.56e1fc2f8f359p-997",
            "-0x1.7e43c8800759cp+996",
            "0x1.921fb54442d18p+1",
        ),  # (1e-300, -1e+300) -> 3.141592653589793, 0.28 ulp
    ],
    "hypot": [
        ("0x1.8000000000000p+1", "0x1.0000000000000p+2", "0x1.4000000000000p+2"),  # (3.0, 4.0) -> 5.0, 0.00 ulp
        (
            "0x1.0000000000000p+0",
            "0x1.0000000000000p+0",
            "0x1.6a09e667f3bcdp+0",
        ),  # (1.0, 1.0) -> 1.4142135623730951, 0.44 ulp
        (
            "0x1.999999999999ap-4",
            "0x1.999999999999ap-3",
            "0x1.c9f25c5bfeddap-3",
        ),  # (0.1, 0.2) -> 0.223606797749979, 0.34 ulp
        (
            "-0x1.6000000000000p+2",
            "0x1.2000000000000p+1",
            "0x1.7c50cefc9feaap+2",
        ),  # (-5.5, 2.25) -> 5.942432162002357, 0.17 ulp
        (
            "0x1.0624dd2f1a9fcp-10",
            "0x1.f400000000000p+9",
            "0x1.f40000000112ep+9",
        ),  # (0.001, 1000.0) -> 1000.0000000005, 0.05 ulp
        (
            "0x1.edd2f1a9fbe77p+6",
            "-0x1.472916872b021p+9",
            "0x1.4ceed4c854db8p+9",
        ),  # (123.456, -654.321) -> 665.8658686079352, 0.16 ulp
        ("0x0.0p+0", "-0x1.0000000000000p+1", "0x1.0000000000000p+1"),  # (0.0, -2.0) -> 2.0, 0.00 ulp
        (
            "0x1.bff2ee48e0530p-333",
            "0x1.bff2ee48e0530p-333",
            "0x1.3cbf6bd3ca8b4p-332",
        ),  # (1e-100, 1e-100) -> 1.414213562373095e-100, 0.25 ulp
        ("0x1.c000000000000p+2", "0x1.8000000000000p+4", "0x1.9000000000000p+4"),  # (7.0, 24.0) -> 25.0, 0.00 ulp
        ("0x1.3333333333333p-2", "0x1.999999999999ap-2", "0x1.0000000000000p-1"),  # (0.3, 0.4) -> 0.5, 0.10 ulp
    ],
}


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_bits(name):
    f = getattr(el, name)
    for *args, want in GOLDEN[name]:
        x = [float.fromhex(a) for a in args]
        assert f(*x).hex() == want, (name, args)
        assert getattr(jit, name)(*x).hex() == want, (name, args)


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_bits_are_within_the_bound_of_mpmath(name):
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.prec = 200
    exact = _exact(name)
    for *args, want in GOLDEN[name]:
        assert _ulps(float.fromhex(want), exact(*(mpmath.mpf(float.fromhex(a)) for a in args))) < BOUND.get(name, 1.0)
