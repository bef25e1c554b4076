"""The AU and MU arithmetic on raw 32-bit words (docs/isa.md, "Arithmetic").

The one implementation of the machine's numbers, used by the simulator and by the IR
evaluator alike.  Words use the IEEE single layout; the APAC has no rounding modes, no
denormals and no infinities (the paper, "Special Purpose Processor Architecture"):

- a word whose exponent field is 0 is zero; every zero result is the word 0x00000000;
- MU: the exact 48-bit product of the 24-bit significands, truncated to 24 bits;
- AU: the smaller operand is aligned to the larger one's exponent and truncated there
  (no guard bits), the aligned values are added exactly, and the sum is truncated to
  24 bits;
- a result below 2**-126 in magnitude becomes zero, one of 2**128 or more is an
  overflow fault (`ArithmeticOverflow`), and so is an operand with exponent field 255.

How it is computed: a float32 operand is exact in float64, the 48-bit product is exact
in float64, and so is the sum of the larger operand and the aligned, truncated smaller
one (at most 26 significant bits).  Truncation to 24 bits is then a mask of the float64
bit pattern.  `ieee=True` replaces all of this by numpy's float32 round-to-nearest.

Every function takes and returns numpy arrays of dtype uint32 (or anything numpy turns
into one) and works elementwise.
"""

from __future__ import annotations

import math
import struct

import numpy as np

from apacc.errors import ArithmeticOverflow

_EXP_MASK = np.uint32(0x7F800000)
_F64_DROP = np.int64((1 << 29) - 1)  # float64 has 52 fraction bits, float32 keeps 23
_MIN_NORMAL = 2.0**-126
FLOAT32_MAX = (2.0 - 2.0**-23) * 2.0**127
"""The largest magnitude of a float32 word (3.4028235e+38): a constant beyond it has no word."""
_OVERFLOW = 2.0**128
_F32 = struct.Struct("<f")
_U32 = struct.Struct("<I")


def words(values) -> np.ndarray:
    """Raw words of float values, rounded to nearest float32 (how the host sends numbers)."""
    w = np.atleast_1d(np.asarray(values, dtype=np.float32)).view(np.uint32).copy()
    w[(w & _EXP_MASK) == 0] = 0
    return w


def values(w) -> np.ndarray:
    """float64 values of raw words; exponent-0 words are 0.0."""
    w = np.asarray(w, dtype=np.uint32)
    f = w.view(np.float32).astype(np.float64)
    return np.where((w & _EXP_MASK) == 0, 0.0, f)


def au_add(a, b, ieee: bool = False) -> np.ndarray:
    """AU result words for operand words `a`, `b` (docs/isa.md, "AU")."""
    a, b = _operands(a, b)
    if ieee:
        return _ieee(np.add, a, b)
    fa, fb = values(a), values(b)
    a_big = np.abs(fa) >= np.abs(fb)
    big = np.where(a_big, fa, fb)
    small = np.where(a_big, fb, fa)
    big_exp = np.where(a_big, a, b) >> np.uint32(23) & np.uint32(0xFF)
    ulp = np.ldexp(1.0, big_exp.astype(np.int64) - 150)
    aligned = np.trunc(small / ulp) * ulp
    return _result(np.where(big == 0.0, 0.0, big + aligned))


def mu_mul(a, b, ieee: bool = False) -> np.ndarray:
    """MU result words for operand words `a`, `b` (docs/isa.md, "MU")."""
    a, b = _operands(a, b)
    if ieee:
        return _ieee(np.multiply, a, b)
    return _result(values(a) * values(b))


def flags(result_word: int) -> tuple[bool, bool, bool]:
    """(positive, negative, zero) of an AU result word (docs/isa.md, "Flags")."""
    zero = (result_word & 0x7F800000) == 0
    negative = not zero and bool(result_word >> 31)
    return (not zero and not negative, negative, zero)


def _operands(a, b) -> tuple[np.ndarray, np.ndarray]:
    a = np.atleast_1d(np.asarray(a, dtype=np.uint32))
    b = np.atleast_1d(np.asarray(b, dtype=np.uint32))
    bad = ((a & _EXP_MASK) == _EXP_MASK) | ((b & _EXP_MASK) == _EXP_MASK)
    if bad.any():
        i = int(np.argmax(bad))
        raise ArithmeticOverflow(f"operand with exponent field 255 (lane {i})", i)
    wide_a, wide_b = np.broadcast_arrays(a, b)
    return wide_a, wide_b


def _truncate24(x: np.ndarray) -> np.ndarray:
    """x (float64) truncated toward zero to 24 significant bits."""
    bits = np.ascontiguousarray(x, dtype=np.float64).view(np.int64)
    return (bits & ~_F64_DROP).view(np.float64)


def _result(exact: np.ndarray) -> np.ndarray:
    r = _truncate24(exact)
    r = np.where(np.abs(r) < _MIN_NORMAL, 0.0, r)
    over = np.abs(r) >= _OVERFLOW
    if over.any():
        i = int(np.argmax(over))
        raise ArithmeticOverflow(f"result {exact.flat[i]:.9g} overflows float32 (lane {i})", i)
    return _canonical_zero(r.astype(np.float32).view(np.uint32), r)


def _ieee(fn, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    with np.errstate(over="ignore", invalid="ignore"):
        r = fn(a.view(np.float32), b.view(np.float32))
    bad = ~np.isfinite(r)
    if bad.any():
        i = int(np.argmax(bad))
        raise ArithmeticOverflow(f"result overflows float32 (lane {i})", i)
    return _canonical_zero(r.view(np.uint32).copy(), r)


def _canonical_zero(w: np.ndarray, value: np.ndarray) -> np.ndarray:
    w[np.asarray(value == 0.0)] = 0
    return w


# --- Scalar words: the reference simulator's path --------------------------------------
#
# The same rules, written out on integer significands the way docs/isa.md states them, one
# pair of words at a time.  Tests hold these against the vectorised functions above and
# against exact rational arithmetic.

_SIG_BITS = 24
_HIDDEN = 1 << (_SIG_BITS - 1)
_FRAC_MASK = _HIDDEN - 1
_EXP_MAX = 0xFF
_BIAS = 127


def _split(word: int) -> tuple[int, int, int]:
    """(sign, biased exponent, 24-bit significand) of an operand word; significand 0 for
    zero.  An exponent field of 255 is a fault (docs/isa.md, "Arithmetic")."""
    exp = (word >> 23) & _EXP_MAX
    if exp == _EXP_MAX:
        raise ArithmeticOverflow(f"operand 0x{word:08x} has exponent field 255")
    if exp == 0:
        return 0, 0, 0
    return word >> 31, exp, (word & _FRAC_MASK) | _HIDDEN


def _join(sign: int, exp: int, sig: int) -> int:
    """The word of a normalised result (sig in [2^23, 2^24)): +0 below 2^-126, overflow
    fault at 2^128 or more."""
    if exp <= 0:
        return 0
    if exp >= _EXP_MAX:
        value = sig * 2.0 ** (exp - _BIAS - _SIG_BITS + 1)
        raise ArithmeticOverflow(f"result {'-' if sign else ''}{value:.9g} overflows float32")
    return (sign << 31) | (exp << 23) | (sig & _FRAC_MASK)


def mu_mul_word(a: int, b: int, ieee: bool = False) -> int:
    """MU result word for operand words `a`, `b` (docs/isa.md, "MU"): the exact 48-bit
    significand product, at most one right shift, truncated to 24 bits."""
    if ieee:
        return int(mu_mul(a, b, ieee=True)[0])
    sa, ea, ma = _split(a)
    sb, eb, mb = _split(b)
    if ma == 0 or mb == 0:
        return 0
    product = ma * mb  # in [2^46, 2^48)
    exp = ea + eb - _BIAS
    if product >> (2 * _SIG_BITS - 1):
        return _join(sa ^ sb, exp + 1, product >> _SIG_BITS)
    return _join(sa ^ sb, exp, product >> (_SIG_BITS - 1))


def au_add_word(a: int, b: int, ieee: bool = False) -> int:
    """AU result word for operand words `a`, `b` (docs/isa.md, "AU"): align the smaller
    significand by truncating right shifts, add or subtract by sign, normalise (one
    truncating right shift on carry-out, left shifts after cancellation)."""
    if ieee:
        return int(au_add(a, b, ieee=True)[0])
    sa, ea, ma = _split(a)
    sb, eb, mb = _split(b)
    if ma == 0:
        return b if mb else 0
    if mb == 0:
        return a
    if (ea, ma) < (eb, mb):
        sa, ea, ma, sb, eb, mb = sb, eb, mb, sa, ea, ma
    aligned = mb >> (ea - eb)
    if sa == sb:
        sig = ma + aligned
        if sig >> _SIG_BITS:
            return _join(sa, ea + 1, sig >> 1)
        return _join(sa, ea, sig)
    sig = ma - aligned
    if sig == 0:
        return 0
    shift = _SIG_BITS - sig.bit_length()
    return _join(sa, ea - shift, sig << shift)


# --- Scalar values: the fast simulator's path ------------------------------------------
#
# The fast simulator keeps each register as a Python float holding the word's value exactly
# (float64 holds every float32) and inlines the two templates below into the code it
# generates, with `{x}`, `{y}` the operands and `{r}` the result.  No function is called on
# the usual path:
#
# - MU: the product p = x * y is exact (48 bits).  Veltkamp's split, c = p * (2^29 + 1),
#   r = c - (c - p), rounds p to the nearest 24-bit number (Boldo 2006, "Pitfalls of a full
#   floating-point proof"); if that went away from zero, r * (1 - 2^-24) rounded to 24 bits
#   the same way is the 24-bit neighbour toward zero.  So r = p truncated to 24 bits.
# - AU, operands of one sign: s = x + y is exact whenever the exponent gap is below 24, and
#   then aligning with truncation first changes nothing, so r = s truncated as above; for a
#   larger gap the rounding of s cannot reach the next 24-bit number, so the same holds.
# - AU, operands of opposite signs: the result is exactly big - trunc(small), i.e. s rounded
#   away from zero onto the grid U of the larger operand's last significand bit (no final
#   truncation is needed: the result always fits in 24 bits).  U comes from math.ulp; the
#   rounding to the grid is the add-and-subtract of M = 1.5 * 2^52 * U.
#
# A zero, underflowing or overflowing result leaves the fast test ranges and is recomputed
# by `_mul_slow` / `_add_slow` through the word functions above, which return +0 or raise
# `ArithmeticOverflow`.  An operand that is not a float (an undefined register, a word with
# exponent field 255) makes the inlined code raise TypeError, which the simulator turns into
# the exact fault.

_SPLIT = repr(float((1 << 29) + 1))
_BELOW_ONE = repr(1.0 - 2.0**-24)
_MIN = repr(_MIN_NORMAL)
_OVER = repr(_OVERFLOW)
_GRID = repr(2.0**29)
_MAGIC = repr(1.5 * 2.0**52)

_TRUNCATE_SOURCE = f"""\
c = {{v}} * {_SPLIT}
{{r}} = c - (c - {{v}})
if {{v}} > 0.0:
    if {{r}} > {{v}}:
        q = {{r}} * {_BELOW_ONE}; c = q * {_SPLIT}; {{r}} = c - (c - q)
    if not {_MIN} <= {{r}} < {_OVER}: {{r}} = {{slow}}({{x}}, {{y}})
else:
    if {{r}} < {{v}}:
        q = {{r}} * {_BELOW_ONE}; c = q * {_SPLIT}; {{r}} = c - (c - q)
    if not -{_OVER} < {{r}} <= -{_MIN}: {{r}} = {{slow}}({{x}}, {{y}})
"""

MUL_SOURCE = "p = {x} * {y}\n" + _TRUNCATE_SOURCE.replace("{v}", "p").replace(
    "{slow}", "_mul_slow")
"""Inline source of one MU operation on float values `{x}`, `{y}` into `{r}`."""

ADD_SOURCE = (
    "s = {x} + {y}\n"
    "if ({x} >= 0.0) is ({y} >= 0.0):\n"
    + "".join("    " + line + "\n" for line in _TRUNCATE_SOURCE.replace("{v}", "s").replace(
        "{slow}", "_add_slow").splitlines())
    + "else:\n"
    f"    U = ulp({{x}} if (s >= 0.0) is ({{x}} >= 0.0) else {{y}}) * {_GRID}\n"
    f"    M = U * {_MAGIC}\n"
    "    {r} = (s + M) - M\n"
    "    if s > 0.0:\n"
    "        if {r} < s: {r} += U\n"
    f"        if {{r}} < {_MIN}: {{r}} = _add_slow({{x}}, {{y}})\n"
    "    else:\n"
    "        if {r} > s: {r} -= U\n"
    f"        if {{r}} > -{_MIN}: {{r}} = _add_slow({{x}}, {{y}})\n"
)
"""Inline source of one AU operation on float values `{x}`, `{y}` into `{r}`."""


def word_value(word: int) -> float:
    """The value of a word as a Python float (exact); exponent-0 words are 0.0.  Words with
    exponent field 255 give inf or nan."""
    if (word >> 23) & _EXP_MAX == 0:
        return 0.0
    return _F32.unpack(_U32.pack(word))[0]


def value_word(value: float) -> int:
    """The word of a value that is exactly a float32 (as every result is); 0.0 -> 0."""
    if value == 0.0:
        return 0
    return _U32.unpack(_F32.pack(value))[0]


def _mul_slow(x: float, y: float) -> float:
    return word_value(mu_mul_word(value_word(x), value_word(y)))


def _add_slow(x: float, y: float) -> float:
    return word_value(au_add_word(value_word(x), value_word(y)))


FAST_NAMESPACE = {"ulp": math.ulp, "_mul_slow": _mul_slow, "_add_slow": _add_slow}
"""The names the inlined sources use; code that inlines them runs with these in scope."""


def _scalar_function(name: str, source: str):
    body = source.format(x="x", y="y", r="r")
    text = f"def {name}(x, y):\n" + "".join("    " + ln + "\n" for ln in body.splitlines())
    namespace = dict(FAST_NAMESPACE)
    exec(compile(text + "    return r\n", f"<apacc.arith {name}>", "exec"), namespace)
    return namespace[name]


mu_mul_value = _scalar_function("mu_mul_value", MUL_SOURCE)
mu_mul_value.__doc__ = "MU on float values (the inlined `MUL_SOURCE` as a function)."
au_add_value = _scalar_function("au_add_value", ADD_SOURCE)
au_add_value.__doc__ = "AU on float values (the inlined `ADD_SOURCE` as a function)."


# --- float64 values over arrays: the batch simulator's path ----------------------------
#
# Arrays of float64 holding word values exactly (`values`), computed without
# data-dependent branches (a random mask costs numpy far more than arithmetic does):
#
# - MU: the exact product truncated to 24 bits by masking the float64 bits;
# - AU: with e the larger operand's exponent, both operands are scaled by 2^(23 - e) and
#   truncated to integers: the larger one is unchanged, the smaller one aligned exactly as
#   the AU's shifter does (truncating right shifts).  The integer sum is exact; scaled back
#   and truncated to 24 bits it is the result (for opposite signs it already fits in 24
#   bits; for equal signs truncating the aligned operand first changes nothing).  Scaling by
#   a power of two is exact; 2^e and 2^-e come straight from the exponent bits;
# - results below 2^-126 become zero (possibly -0.0: `f64_words` makes every zero word 0).
# A non-finite operand (exponent field 255) gives a non-finite result and so the overflow
# error, like a result of 2^128 or more.

_F64_EXP = np.int64(0x7FF0000000000000)
_F64_EXP_FLOOR = np.int64(0x2D30000000000000)  # 2^-300: below any operand's exponent
_F64_INVERSE = np.int64(0x7FE0000000000000)  # bits(2^-e) = this - bits(2^e)


def mu_mul_f64(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """MU on float64 value arrays (bit-identical to `mu_mul` on their words)."""
    with np.errstate(invalid="ignore"):
        p = np.multiply(x, y)
    p.view(np.int64)[...] &= ~_F64_DROP
    return _finish_f64(p)


def au_add_f64(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """AU on float64 value arrays (bit-identical to `au_add` on their words)."""
    top = np.maximum(np.bitwise_and(x.view(np.int64), _F64_EXP),
                     np.bitwise_and(y.view(np.int64), _F64_EXP))
    np.maximum(top, _F64_EXP_FLOOR, out=top)
    down = np.subtract(_F64_INVERSE, top)
    grid, scale = top.view(np.float64), down.view(np.float64)
    grid *= 2.0**-23  # the larger operand's last significand bit
    scale *= 2.0**23
    with np.errstate(invalid="ignore"):
        s = np.multiply(x, scale)
        np.trunc(s, out=s)
        aligned = np.multiply(y, scale)
        np.trunc(aligned, out=aligned)
        s += aligned
        s *= grid
    s.view(np.int64)[...] &= ~_F64_DROP
    return _finish_f64(s)


def f64_words(v: np.ndarray) -> np.ndarray:
    """Words of float64 values that are exactly float32 (results); zeros -> word 0."""
    v = np.asarray(v, dtype=np.float64)
    w = v.astype(np.float32).view(np.uint32)
    return np.where(v == 0.0, np.uint32(0), w)


def _finish_f64(r: np.ndarray) -> np.ndarray:
    """Overflow check and underflow to zero, with reductions (the usual case needs no
    per-element masks)."""
    if not r.size:
        return r
    mag = np.abs(r)
    if not mag.max() < _OVERFLOW:  # also true for a nan
        with np.errstate(invalid="ignore"):
            i = int(np.argmin((mag < _OVERFLOW).ravel()))
        raise ArithmeticOverflow(f"result {r.flat[i]:.9g} overflows float32 (lane {i})", i)
    if mag.min() < _MIN_NORMAL:
        r[mag < _MIN_NORMAL] = 0.0
    return r
