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

import numpy as np

from apacc.errors import ArithmeticOverflow

_EXP_MASK = np.uint32(0x7F800000)
_F64_DROP = np.int64((1 << 29) - 1)  # float64 has 52 fraction bits, float32 keeps 23
_MIN_NORMAL = 2.0**-126
_OVERFLOW = 2.0**128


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


def add_values(x, y, ieee: bool = False) -> np.ndarray:
    """Convenience for tests and notebooks: AU on float values, float64 values back."""
    return values(au_add(words(x), words(y), ieee))


def mul_values(x, y, ieee: bool = False) -> np.ndarray:
    """Convenience for tests and notebooks: MU on float values, float64 values back."""
    return values(mu_mul(words(x), words(y), ieee))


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
    return np.broadcast_arrays(a, b)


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
