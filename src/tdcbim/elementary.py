"""Elementary functions with the same bits on every machine.

The C library's `exp`, `log`, `tanh`, `sin`, ... are not the same everywhere: glibc
picks an FMA or AVX2 variant of some of them by CPU at load time, NumPy dispatches its
`exp`, `log` and `tanh` loops by SIMD level, and other C libraries (musl, macOS, MSVC)
have other algorithms. Each is accurate to about an ulp, but not to the same last bit,
and a learning loop amplifies a last-bit difference into another run. The model takes
its elementary functions from here instead: the classic fdlibm algorithms (FreeBSD msun,
openlibm; MOM6's `exp_repro` is the same idea), ported line by line with their hex
constants, built from IEEE-754 double `+ - * /`, comparisons, `math.sqrt` (correctly
rounded), `abs` and exact bit moves only. No call reaches the C library's math, and
nothing is fused: Python floats and numba without fastmath round every operation on its
own, so the same bits come out of both, on every CPU and OS.

| function | algorithm (fdlibm / FreeBSD msun file)                       | domain                    | max ulp |
|----------|-------------------------------------------------------------|---------------------------|---------|
| exp      | x = k ln2 + r, rational in r*r, times 2^k (e_exp.c)         | all doubles               | 0.876   |
| expm1    | x = k ln2 + r + c, rational R1 in r*r (s_expm1.c)           | all doubles               | 0.807   |
| log      | x = 2^k (1 + f), s = f/(2+f), Lg polynomial (e_log.c)       | all doubles               | 0.848   |
| tanh     | from expm1(2 abs(x)) (s_tanh.c)                             | all doubles               | 2.134   |
| sin, cos | Cody-Waite by pi/2 (e_rem_pio2.c, to its medium path),      | abs(x) < 0x1.921fbp+20    | 0.766   |
|          | k_sin.c, k_cos.c (s_sin.c, s_cos.c)                         | (~2^20 pi/2), else NaN    |         |
| atan     | atan(c) + atan((x - c)/(1 + x c)), aT polynomial (s_atan.c) | all doubles               | 0.784   |
| atan2    | atan(abs(y/x)), placed by quadrant (e_atan2.c)              | all doubles               | 1.434   |
| hypot    | sqrt(x*x + y*y), written out                                | abs(x), abs(y) < 1e150    | 1.181   |
| sigmoid  | 1 / (1 + exp(-v))                                           | all doubles               | 2.397   |

Max ulp: the largest error found against mpmath at 200 bits on 10**6 seeded points a
function over its ranges (tools/elementary_accuracy.py prints the table by range). fdlibm
claims < 1 ulp for exp, expm1, log, sin, cos and atan; tanh, atan2, hypot and sigmoid
round more than once after an accurate function and claim nothing. The port is exact:
its bits are openlibm's (built from source, gcc -O3, no FMA) on 4,000,000 points a
function and every pair of special values (tools/elementary_accuracy.py --openlibm).
Speed, in a numba loop against math's (glibc's, table-driven): exp and log take about
2x the time of math.exp and math.log (a division where glibc looks up a table); expm1,
tanh, sin, cos and atan about the same as math's.

What differs from the C sources:
- sin and cos return NaN from abs(x) >= 0x1.921fbp+20 (1647099.0, just under 2^20 pi/2)
  on, where fdlibm calls its Payne-Hanek reduction (k_rem_pio2.c): the model takes sin
  and cos of headings wrapped to [-pi, pi) and of small geometric angles only.
- hypot is not overflow-safe (fdlibm's e_hypot.c scales): it is used on small coordinates.
- A NaN argument comes back as NaN (`x + x`, as in fdlibm); an invalid one (log of a
  negative number, sin of infinity) gives the one quiet NaN `float("nan")`, not the
  CPU's default NaN (whose sign bit differs between x86 and ARM). No floating-point
  exception flag is raised on purpose (fdlibm's `huge*huge` and `tiny` tricks).

Calling them. Each public name (exp, expm1, log, tanh, sin, cos, atan, atan2, hypot,
sigmoid) here is the plain Python function: this module imports no numba, so that the
oracle, the arena and the Snakefile load none. elementary_jit.py compiles the same
functions, `njit(cache=True, inline="always", error_model="numpy")`, under the same
names, with the same bits: numba code calls those (inlined in the caller's IR). A
numba caller passing an integer gets a typing error. numba's caches key an inlined
function on its caller's file and these on this file only: after changing this file,
delete the caches (the .nbi and .nbc files under src/) or touch the callers.
"""

from __future__ import annotations

import math
import struct

# ---------------------------------------------------------------- exact bit moves

# fdlibm reads and writes the words of a double. Here _bits and _from_bits go through
# struct; elementary_jit.py makes each one LLVM bitcast when compiled (a register move:
# nothing allocated). _portable lists the plain functions built on them, which
# elementary_jit.py lets numba compile, so that each function below is the one source
# for both.

_F64 = struct.Struct("<d")
_I64 = struct.Struct("<q")
_U64 = struct.Struct("<Q")


def _bits(x):
    """The 64 bits of the double x as a signed integer."""
    return _I64.unpack(_F64.pack(x))[0]


def _from_bits(i):
    """The double whose 64 bits are the integer i (taken modulo 2**64)."""
    return _F64.unpack(_U64.pack(i & 0xFFFFFFFFFFFFFFFF))[0]


PORTABLE = []  # the functions numba may compile, in order (elementary_jit.py registers them)


def _portable(fn):
    """List the plain Python function fn for elementary_jit.py to register with numba."""
    PORTABLE.append(fn)
    return fn


@_portable
def _words(hi, lo):
    """The double with high word hi and low word lo (fdlibm's INSERT_WORDS)."""
    return _from_bits((hi << 32) | lo)


@_portable
def _high(x):
    """The high word of x, signed (fdlibm's GET_HIGH_WORD into an int32_t)."""
    return _bits(x) >> 32


@_portable
def _low(x):
    """The low word of x (fdlibm's GET_LOW_WORD)."""
    return _bits(x) & 0xFFFFFFFF


# ---------------------------------------------------------------- constants (fdlibm's hex words)

one = 1.0
two = 2.0
half = 0.5
INF = float("inf")
NAN = float("nan")  # the quiet NaN 0x7ff8000000000000, on every machine
two54 = _words(0x43500000, 0x00000000)
twom1000 = _words(0x01700000, 0x00000000)  # 2**-1000
two1023 = _words(0x7FE00000, 0x00000000)  # 2**1023 (e_exp.c's 0x1p1023)
toint = _words(0x43380000, 0x00000000)  # 0x1.8p52, e_rem_pio2.c's rint constant

# e_exp.c and s_expm1.c (ln2HI[0], ln2LO[0] of e_exp.c are e_log.c's ln2_hi, ln2_lo)
o_threshold = _words(0x40862E42, 0xFEFA39EF)  # 7.09782712893383973096e+02
u_threshold = _words(0xC0874910, 0xD52D3051)  # -7.45133219101941108420e+02
ln2_hi = _words(0x3FE62E42, 0xFEE00000)  # 6.93147180369123816490e-01
ln2_lo = _words(0x3DEA39EF, 0x35793C76)  # 1.90821492927058770002e-10
invln2 = _words(0x3FF71547, 0x652B82FE)  # 1.44269504088896338700e+00
P1 = _words(0x3FC55555, 0x5555553E)  # 1.66666666666666019037e-01
P2 = _words(0xBF66C16C, 0x16BEBD93)  # -2.77777777770155933842e-03
P3 = _words(0x3F11566A, 0xAF25DE2C)  # 6.61375632143793436117e-05
P4 = _words(0xBEBBBD41, 0xC5D26BF1)  # -1.65339022054652515390e-06
P5 = _words(0x3E663769, 0x72BEA4D0)  # 4.13813679705723846039e-08
E = _words(0x4005BF0A, 0x8B145769)  # 2.718281828459045235360, openlibm's exp(1.0)

# s_expm1.c: Qn scaled by 2**n, for R(2*z) with z = x*x/2
Q1 = _words(0xBFA11111, 0x111110F4)  # -3.33333333333331316428e-02
Q2 = _words(0x3F5A01A0, 0x19FE5585)  # 1.58730158725481460165e-03
Q3 = _words(0xBF14CE19, 0x9EAADBB7)  # -7.93650757867487942473e-05
Q4 = _words(0x3ED0CFCA, 0x86E65239)  # 4.00821782732936239552e-06
Q5 = _words(0xBE8AFDB7, 0x6E09C32D)  # -2.01099218183624371326e-07

# e_log.c
Lg1 = _words(0x3FE55555, 0x55555593)  # 6.666666666666735130e-01
Lg2 = _words(0x3FD99999, 0x9997FA04)  # 3.999999999940941908e-01
Lg3 = _words(0x3FD24924, 0x94229359)  # 2.857142874366239149e-01
Lg4 = _words(0x3FCC71C5, 0x1D8E78AF)  # 2.222219843214978396e-01
Lg5 = _words(0x3FC74664, 0x96CB03DE)  # 1.818357216161805012e-01
Lg6 = _words(0x3FC39A09, 0xD078C69F)  # 1.531383769920937332e-01
Lg7 = _words(0x3FC2F112, 0xDF3E5244)  # 1.479819860511658591e-01
third = 0.33333333333333333  # e_log.c's literal, the double nearest 1/3

# k_sin.c
S1 = _words(0xBFC55555, 0x55555549)  # -1.66666666666666324348e-01
S2 = _words(0x3F811111, 0x1110F8A6)  # 8.33333333332248946124e-03
S3 = _words(0xBF2A01A0, 0x19C161D5)  # -1.98412698298579493134e-04
S4 = _words(0x3EC71DE3, 0x57B1FE7D)  # 2.75573137070700676789e-06
S5 = _words(0xBE5AE5E6, 0x8A2B9CEB)  # -2.50507602534068634195e-08
S6 = _words(0x3DE5D93A, 0x5ACFD57C)  # 1.58969099521155010221e-10

# k_cos.c
C1 = _words(0x3FA55555, 0x5555554C)  # 4.16666666666666019037e-02
C2 = _words(0xBF56C16C, 0x16C15177)  # -1.38888888888741095749e-03
C3 = _words(0x3EFA01A0, 0x19CB1590)  # 2.48015872894767294178e-05
C4 = _words(0xBE927E4F, 0x809C52AD)  # -2.75573143513906633035e-07
C5 = _words(0x3E21EE9E, 0xBDB4B1C4)  # 2.08757232129817482790e-09
C6 = _words(0xBDA8FAE9, 0xBE8838D4)  # -1.13596475577881948265e-11

# e_rem_pio2.c: 53 bits of 2/pi, and pi/2 in three 33-bit pieces, each with its tail
invpio2 = _words(0x3FE45F30, 0x6DC9C883)  # 6.36619772367581382433e-01
pio2_1 = _words(0x3FF921FB, 0x54400000)  # 1.57079632673412561417e+00
pio2_1t = _words(0x3DD0B461, 0x1A626331)  # 6.07710050650619224932e-11
pio2_2 = _words(0x3DD0B461, 0x1A600000)  # 6.07710050630396597660e-11
pio2_2t = _words(0x3BA3198A, 0x2E037073)  # 2.02226624879595063154e-21
pio2_3 = _words(0x3BA3198A, 0x2E000000)  # 2.02226624871116645580e-21
pio2_3t = _words(0x397B839A, 0x252049C1)  # 8.47842766036889956997e-32

# s_atan.c: atan(0.5), atan(1), atan(1.5), atan(inf), each as hi + lo, and aT[0..10]
atanhi0 = _words(0x3FDDAC67, 0x0561BB4F)  # 4.63647609000806093515e-01
atanhi1 = _words(0x3FE921FB, 0x54442D18)  # 7.85398163397448278999e-01
atanhi2 = _words(0x3FEF730B, 0xD281F69B)  # 9.82793723247329054082e-01
atanhi3 = _words(0x3FF921FB, 0x54442D18)  # 1.57079632679489655800e+00
atanlo0 = _words(0x3C7A2B7F, 0x222F65E2)  # 2.26987774529616870924e-17
atanlo1 = _words(0x3C81A626, 0x33145C07)  # 3.06161699786838301793e-17
atanlo2 = _words(0x3C700788, 0x7AF0CBBD)  # 1.39033110312309984516e-17
atanlo3 = _words(0x3C91A626, 0x33145C07)  # 6.12323399573676603587e-17
aT0 = _words(0x3FD55555, 0x5555550D)  # 3.33333333333329318027e-01
aT1 = _words(0xBFC99999, 0x9998EBC4)  # -1.99999999998764832476e-01
aT2 = _words(0x3FC24924, 0x920083FF)  # 1.42857142725034663711e-01
aT3 = _words(0xBFBC71C6, 0xFE231671)  # -1.11111104054623557880e-01
aT4 = _words(0x3FB745CD, 0xC54C206E)  # 9.09088713343650656196e-02
aT5 = _words(0xBFB3B0F2, 0xAF749A6D)  # -7.69187620504482999495e-02
aT6 = _words(0x3FB10D66, 0xA0D03D51)  # 6.66107313738753120669e-02
aT7 = _words(0xBFADDE2D, 0x52DEFD9A)  # -5.83357013379057348645e-02
aT8 = _words(0x3FA97B4B, 0x24760DEB)  # 4.97687799461593236017e-02
aT9 = _words(0xBFA2B444, 0x2C6A6C2F)  # -3.65315727442169155270e-02
aT10 = _words(0x3F90AD3A, 0xE322DA11)  # 1.62858201153657823623e-02

# e_atan2.c
pi_o_4 = _words(0x3FE921FB, 0x54442D18)  # 7.8539816339744827900E-01
pi_o_2 = _words(0x3FF921FB, 0x54442D18)  # 1.5707963267948965580E+00
pi = _words(0x400921FB, 0x54442D18)  # 3.1415926535897931160E+00
pi_lo = _words(0x3CA1A626, 0x33145C07)  # 1.2246467991473531772E-16

# ---------------------------------------------------------------- exp, expm1, log, tanh


@_portable
def _exp(x):
    """e_exp.c: exp(x) = 2^k exp(r), x = k ln2 + r, abs(r) <= ln2 / 2."""
    hx = _high(x)
    xsb = (hx >> 31) & 1  # sign bit of x
    hx &= 0x7FFFFFFF  # high word of abs(x)
    # non-finite, overflow and underflow
    if hx >= 0x40862E42:
        if hx >= 0x7FF00000:
            if ((hx & 0xFFFFF) | _low(x)) != 0:
                return x + x  # NaN
            return x if xsb == 0 else 0.0  # exp(+-inf) = inf, 0
        if x > o_threshold:
            return INF
        if x < u_threshold:
            return 0.0
    if x == 1.0:
        return E  # openlibm: the correctly rounded e rather than fdlibm's next double up
    # reduction: x = k ln2 + (hi - lo)
    hi = 0.0
    lo = 0.0
    k = 0
    if hx > 0x3FD62E42:  # abs(x) > ln2 / 2
        if hx < 0x3FF0A2B2:  # and abs(x) < 3 ln2 / 2
            if xsb == 0:
                hi = x - ln2_hi
                lo = ln2_lo
                k = 1
            else:
                hi = x + ln2_hi
                lo = -ln2_lo
                k = -1
        else:
            k = int(invln2 * x + (half if xsb == 0 else -half))
            t = float(k)
            hi = x - t * ln2_hi  # exact
            lo = t * ln2_lo
        x = hi - lo
    elif hx < 0x3E300000:  # abs(x) < 2**-28
        return one + x
    # polynomial: c = r - r^2 (P1 + ... + P5 r^8), exp(r) = 1 + r + r c / (2 - c)
    t = x * x
    c = x - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))))
    if k == 0:
        return one - ((x * c) / (c - 2.0) - x)
    y = one - ((lo - (x * c) / (2.0 - c)) - hi)
    # reconstruction: y * 2^k, exact except for a subnormal result (one rounding)
    if k >= -1021:
        if k == 1024:
            return y * 2.0 * two1023
        return y * _from_bits((0x3FF + k) << 52)
    return y * _from_bits((0x3FF + k + 1000) << 52) * twom1000


@_portable
def _expm1(x):
    """s_expm1.c: exp(x) - 1, accurate near 0; x = k ln2 + r + c."""
    hx = _high(x)
    xsb = hx < 0  # sign of x
    hx &= 0x7FFFFFFF  # high word of abs(x)
    # huge and non-finite
    if hx >= 0x4043687A:  # abs(x) >= 56 ln2
        if hx >= 0x40862E42:  # abs(x) >= 709.78...
            if hx >= 0x7FF00000:
                if ((hx & 0xFFFFF) | _low(x)) != 0:
                    return x + x  # NaN
                return -1.0 if xsb else x  # expm1(+-inf) = inf, -1
            if x > o_threshold:
                return INF
        if xsb:
            return -1.0  # x < -56 ln2
    # reduction: x = k ln2 + r, r = hi - lo rounded, c its rounding error
    c = 0.0
    k = 0
    if hx > 0x3FD62E42:  # abs(x) > ln2 / 2
        if hx < 0x3FF0A2B2:  # and abs(x) < 3 ln2 / 2
            if not xsb:
                hi = x - ln2_hi
                lo = ln2_lo
                k = 1
            else:
                hi = x + ln2_hi
                lo = -ln2_lo
                k = -1
        else:
            k = int(invln2 * x + (-half if xsb else half))
            t = float(k)
            hi = x - t * ln2_hi  # exact
            lo = t * ln2_lo
        x = hi - lo
        c = (hi - x) - lo
    elif hx < 0x3C900000:  # abs(x) < 2**-54
        return x
    # rational approximation: expm1(r) = r - (r e - r^2 / 2)
    hfx = half * x
    hxs = x * hfx
    r1 = one + hxs * (Q1 + hxs * (Q2 + hxs * (Q3 + hxs * (Q4 + hxs * Q5))))
    t = 3.0 - r1 * hfx
    e = hxs * ((r1 - t) / (6.0 - x * t))
    if k == 0:
        return x - (x * e - hxs)  # c is 0
    # reconstruction: 2^k (expm1(r + c) + 1) - 1, arranged by k for accuracy
    twopk = _from_bits((0x3FF + k) << 52)  # 2^k (unused when k == 1024)
    e = x * (e - c) - c
    e -= hxs
    if k == -1:
        return half * (x - e) - half
    if k == 1:
        if x < -0.25:
            return -2.0 * (e - (x + half))
        return one + 2.0 * (x - e)
    if k <= -2 or k > 56:  # exp(x) - 1 suffices
        y = one - (e - x)
        if k == 1024:
            y = y * 2.0 * two1023
        else:
            y = y * twopk
        return y - one
    if k < 20:
        t = _words(0x3FF00000 - (0x200000 >> k), 0)  # 1 - 2^-k
        y = t - (e - x)
        y = y * twopk
    else:
        t = _words((0x3FF - k) << 20, 0)  # 2^-k
        y = x - (e + t)
        y += one
        y = y * twopk
    return y


@_portable
def _log(x):
    """e_log.c: log(x) = k ln2 + log(1 + f), sqrt(2)/2 < 1 + f < sqrt(2)."""
    bits = _bits(x)
    hx = bits >> 32
    lx = bits & 0xFFFFFFFF
    k = 0
    # zero, negative and subnormal
    if hx < 0x00100000:  # x < 2**-1022
        if ((hx & 0x7FFFFFFF) | lx) == 0:
            return -INF  # log(+-0)
        if hx < 0:
            return x + x if x != x else NAN  # log(NaN), log(negative)
        k -= 54
        x *= two54  # scale a subnormal up
        hx = _high(x)
    if hx >= 0x7FF00000:
        return x + x  # inf or NaN
    # reduction: x = 2^k (1 + f)
    k += (hx >> 20) - 1023
    hx &= 0x000FFFFF
    i = (hx + 0x95F64) & 0x100000
    x = _words(hx | (i ^ 0x3FF00000), _low(x))  # normalize x or x/2
    k += i >> 20
    f = x - 1.0
    dk = float(k)
    if (0x000FFFFF & (2 + hx)) < 3:  # -2**-20 <= f < 2**-20
        if f == 0.0:
            if k == 0:
                return 0.0
            return dk * ln2_hi + dk * ln2_lo
        R = f * f * (half - third * f)
        if k == 0:
            return f - R
        return dk * ln2_hi - ((R - dk * ln2_lo) - f)
    # polynomial in s = f / (2 + f): log(1 + f) = 2s + s R(s^2)
    s = f / (2.0 + f)
    z = s * s
    i = hx - 0x6147A
    w = z * z
    j = 0x6B851 - hx
    t1 = w * (Lg2 + w * (Lg4 + w * Lg6))
    t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)))
    i |= j
    R = t2 + t1
    # reconstruction: k ln2_hi + (f - (hfsq - (s (hfsq + R) + k ln2_lo)))
    if i > 0:
        hfsq = half * f * f
        if k == 0:
            return f - (hfsq - s * (hfsq + R))
        return dk * ln2_hi - ((hfsq - (s * (hfsq + R) + dk * ln2_lo)) - f)
    if k == 0:
        return f - s * (f - R)
    return dk * ln2_hi - ((s * (f - R) - dk * ln2_lo) - f)


@_portable
def _tanh(x):
    """s_tanh.c: tanh from expm1 of 2 abs(x), odd."""
    jx = _high(x)
    ix = jx & 0x7FFFFFFF
    if ix >= 0x7FF00000:  # inf or NaN
        if jx >= 0:
            return one / x + one  # tanh(+inf) = 1
        return one / x - one  # tanh(-inf) = -1
    if ix < 0x40360000:  # abs(x) < 22
        if ix < 0x3E300000:  # abs(x) < 2**-28
            return x
        if ix >= 0x3FF00000:  # abs(x) >= 1
            t = _expm1(two * abs(x))
            z = one - two / (t + two)
        else:
            t = _expm1(-two * abs(x))
            z = -t / (t + two)
    else:  # abs(x) >= 22
        z = one
    return z if jx >= 0 else -z


@_portable
def _sigmoid(v):
    """The logistic function, 1 / (1 + exp(-v))."""
    return 1.0 / (1.0 + _exp(-v))


# ---------------------------------------------------------------- sin, cos


@_portable
def _rem_pio2(x):
    """e_rem_pio2.c for pi/4 < abs(x) < 0x1.921fbp+20 (~2^20 pi/2): (n, y0, y1) with
    x = n pi/2 + y0 + y1, abs(y0) <= ~pi/4, y1 the tail of y0."""
    hx = _high(x)
    ix = hx & 0x7FFFFFFF
    if ix <= 0x400F6A7A:  # abs(x) ~<= 5pi/4
        if (ix & 0xFFFFF) != 0x921FB:  # unless abs(x) ~= pi/2 or 2pi/2 (cancellation)
            return _rem_pio2_small(x, hx, 1 if ix <= 0x4002D97C else 2)  # abs(x) ~<= 3pi/4
    elif ix <= 0x401C463B:  # abs(x) ~<= 9pi/4
        if ix <= 0x4015FDBC:  # abs(x) ~<= 7pi/4
            if ix != 0x4012D97C:  # unless abs(x) ~= 3pi/2
                return _rem_pio2_small(x, hx, 3)
        elif ix != 0x401921FB:  # unless abs(x) ~= 4pi/2
            return _rem_pio2_small(x, hx, 4)
    return _rem_pio2_medium(x, ix)


@_portable
def _rem_pio2_small(x, hx, n):
    """x - n pi/2 for n = 1..4 toward 0, in one round good to 85 bits (no cancellation)."""
    fn = float(n)
    if hx > 0:
        z = x - fn * pio2_1  # exact
        y0 = z - fn * pio2_1t
        return n, y0, (z - y0) - fn * pio2_1t
    z = x + fn * pio2_1  # exact
    y0 = z + fn * pio2_1t
    return -n, y0, (z - y0) + fn * pio2_1t


@_portable
def _rem_pio2_medium(x, ix):
    """e_rem_pio2.c's medium path: one, two or three rounds of pi/2 in 33-bit pieces, as
    many as the cancellation needs (85, 118, 151 bits)."""
    fn = (x * invpio2 + toint) - toint  # rint(x 2/pi), round to nearest
    n = int(fn)
    r = x - fn * pio2_1
    w = fn * pio2_1t  # first round, good to 85 bits
    j = ix >> 20
    y0 = r - w
    i = j - ((_high(y0) >> 20) & 0x7FF)
    if i > 16:  # second round, good to 118 bits
        t = r
        w = fn * pio2_2
        r = t - w
        w = fn * pio2_2t - ((t - r) - w)
        y0 = r - w
        i = j - ((_high(y0) >> 20) & 0x7FF)
        if i > 49:  # third round, 151 bits
            t = r
            w = fn * pio2_3
            r = t - w
            w = fn * pio2_3t - ((t - r) - w)
            y0 = r - w
    y1 = (r - y0) - w
    return n, y0, y1


@_portable
def _k_sin(x, y, iy):
    """k_sin.c: sin(x + y) on [-pi/4, pi/4], y the tail of x (iy = 0: y is 0)."""
    z = x * x
    w = z * z
    r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6)
    v = z * x
    if iy == 0:
        return x + v * (S1 + z * r)
    return x - ((z * (half * y - v * r) - y) - v * S1)


@_portable
def _k_cos(x, y):
    """k_cos.c: cos(x + y) on [-pi/4, pi/4], y the tail of x."""
    z = x * x
    w = z * z
    r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6))
    hz = half * z
    w = one - hz
    return w + (((one - w) - hz) + (z * r - x * y))


@_portable
def _out_of_range(x):
    """NaN for sin and cos of NaN (that NaN), inf, and abs(x) >= 0x1.921fbp+20."""
    return x + x if x != x else NAN


@_portable
def _sin(x):
    """s_sin.c: the kernel of x reduced by pi/2, chosen by the quadrant."""
    ix = _high(x) & 0x7FFFFFFF
    if ix <= 0x3FE921FB:  # abs(x) <~ pi/4
        if ix < 0x3E500000:  # abs(x) < 2**-26
            return x
        return _k_sin(x, 0.0, 0)
    if ix >= 0x413921FB:  # abs(x) >~ 2^20 pi/2, inf, NaN
        return _out_of_range(x)
    n, y0, y1 = _rem_pio2(x)
    q = n & 3
    if q == 0:
        return _k_sin(y0, y1, 1)
    if q == 1:
        return _k_cos(y0, y1)
    if q == 2:
        return -_k_sin(y0, y1, 1)
    return -_k_cos(y0, y1)


@_portable
def _cos(x):
    """s_cos.c: the kernel of x reduced by pi/2, chosen by the quadrant."""
    ix = _high(x) & 0x7FFFFFFF
    if ix <= 0x3FE921FB:  # abs(x) <~ pi/4
        if ix < 0x3E46A09E:  # abs(x) < 2**-27 sqrt(2)
            return 1.0
        return _k_cos(x, 0.0)
    if ix >= 0x413921FB:  # abs(x) >~ 2^20 pi/2, inf, NaN
        return _out_of_range(x)
    n, y0, y1 = _rem_pio2(x)
    q = n & 3
    if q == 0:
        return _k_cos(y0, y1)
    if q == 1:
        return -_k_sin(y0, y1, 1)
    if q == 2:
        return -_k_cos(y0, y1)
    return _k_sin(y0, y1, 1)


# ---------------------------------------------------------------- atan, atan2, hypot


@_portable
def _atan(x):
    """s_atan.c: atan(x) = atan(c) + atan((x - c) / (1 + x c)), c in {0, 1/2, 1, 3/2, inf}."""
    hx = _high(x)
    ix = hx & 0x7FFFFFFF
    if ix >= 0x44100000:  # abs(x) >= 2^66, inf, NaN
        if x != x:
            return x + x
        if hx > 0:
            return atanhi3 + atanlo3
        return -atanhi3 - atanlo3
    # reduction to abs(x) < 7/16 around c = atan^-1(hi + lo)
    hi = 0.0
    lo = 0.0
    reduced = True
    if ix < 0x3FDC0000:  # abs(x) < 7/16
        if ix < 0x3E400000:  # abs(x) < 2^-27
            return x
        reduced = False
    else:
        x = abs(x)
        if ix < 0x3FF30000:  # abs(x) < 19/16
            if ix < 0x3FE60000:  # 7/16 <= abs(x) < 11/16
                hi, lo = atanhi0, atanlo0
                x = (2.0 * x - one) / (2.0 + x)
            else:  # 11/16 <= abs(x) < 19/16
                hi, lo = atanhi1, atanlo1
                x = (x - one) / (x + one)
        elif ix < 0x40038000:  # 19/16 <= abs(x) < 39/16
            hi, lo = atanhi2, atanlo2
            x = (x - 1.5) / (one + 1.5 * x)
        else:  # 39/16 <= abs(x) < 2^66
            hi, lo = atanhi3, atanlo3
            x = -1.0 / x
    # polynomial: the sum of aT[i] z^(i+1), in odd and even parts
    z = x * x
    w = z * z
    s1 = z * (aT0 + w * (aT2 + w * (aT4 + w * (aT6 + w * (aT8 + w * aT10)))))
    s2 = w * (aT1 + w * (aT3 + w * (aT5 + w * (aT7 + w * aT9))))
    if not reduced:
        return x - x * (s1 + s2)
    # reconstruction: atan(c) + atan of the reduced x, with the sign of x
    z = hi - ((x * (s1 + s2) - lo) - x)
    return -z if hx < 0 else z


@_portable
def _atan2(y, x):
    """e_atan2.c: atan(abs(y/x)) placed in the quadrant of (x, y); C99 Annex F cases."""
    bx = _bits(x)
    hx = bx >> 32
    lx = bx & 0xFFFFFFFF
    ix = hx & 0x7FFFFFFF
    by = _bits(y)
    hy = by >> 32
    ly = by & 0xFFFFFFFF
    iy = hy & 0x7FFFFFFF
    if x != x or y != y:
        return x + y  # NaN
    if x == 1.0:
        return _atan(y)
    m = ((hy >> 31) & 1) | ((hx >> 30) & 2)  # 2 sign(x) + sign(y)
    # y = 0
    if (iy | ly) == 0:
        if m <= 1:
            return y  # atan2(+-0, +anything) = +-0
        return pi if m == 2 else -pi  # atan2(+-0, -anything) = +-pi
    # x = 0
    if (ix | lx) == 0:
        return -pi_o_2 if hy < 0 else pi_o_2
    # x = +-inf
    if ix == 0x7FF00000:
        if iy == 0x7FF00000:
            if m == 0:
                return pi_o_4
            if m == 1:
                return -pi_o_4
            if m == 2:
                return 3.0 * pi_o_4
            return -3.0 * pi_o_4
        if m == 0:
            return 0.0
        if m == 1:
            return -0.0
        return pi if m == 2 else -pi
    # y = +-inf
    if iy == 0x7FF00000:
        return -pi_o_2 if hy < 0 else pi_o_2
    # z = atan(abs(y/x)), save where the quotient would lose it
    k = (iy - ix) >> 20
    if k > 60:  # abs(y/x) > 2^60
        z = pi_o_2 + half * pi_lo
        m &= 1
    elif hx < 0 and k < -60:  # 0 > abs(y)/x > -2^-60
        z = 0.0
    else:
        z = _atan(abs(y / x))
    # quadrant
    if m == 0:
        return z
    if m == 1:
        return -z
    if m == 2:
        return pi - (z - pi_lo)
    return (z - pi_lo) - pi


@_portable
def _hypot(x, y):
    """sqrt(x*x + y*y) as written: not overflow-safe, for small coordinates only."""
    return math.sqrt(x * x + y * y)


# ---------------------------------------------------------------- the public names

exp = _exp
expm1 = _expm1
log = _log
tanh = _tanh
sigmoid = _sigmoid
sin = _sin
cos = _cos
atan = _atan
atan2 = _atan2
hypot = _hypot

__all__ = ["exp", "expm1", "log", "tanh", "sigmoid", "sin", "cos", "atan", "atan2", "hypot"]
