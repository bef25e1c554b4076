"""apacc.arith against exact rational arithmetic (docs/isa.md, "Arithmetic").

The model below applies the documented rules to `fractions.Fraction` values: the MU product
truncated to 24 significant bits; the AU's smaller operand truncated onto the larger one's
last significand bit, the exact sum truncated to 24 bits; +0 below 2^-126; overflow at 2^128.
Every implementation in apacc.arith (vectorised words, scalar words, inlined scalar values,
float64 arrays) must give the model's word, bit for bit.
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from apacc import arith
from apacc.errors import ArithmeticOverflow

OVERFLOW = "overflow"


def frac_of(word: int) -> Fraction:
    exp = (word >> 23) & 0xFF
    if exp == 0:
        return Fraction(0)
    value = Fraction((word & 0x7FFFFF) | 0x800000) * Fraction(2) ** (exp - 150)
    return -value if word >> 31 else value


def exponent(q: Fraction) -> int:
    """e with 2^e <= |q| < 2^(e+1), for q != 0."""
    q = abs(q)
    e = q.numerator.bit_length() - q.denominator.bit_length()
    while Fraction(2) ** e > q:
        e -= 1
    while Fraction(2) ** (e + 1) <= q:
        e += 1
    return e


def truncate(q: Fraction, unit: Fraction) -> Fraction:
    """q truncated toward zero onto multiples of `unit`."""
    n = abs(q) // unit * unit
    return -n if q < 0 else n


def truncate24(q: Fraction) -> Fraction:
    if q == 0:
        return q
    return truncate(q, Fraction(2) ** (exponent(q) - 23))


def word_of(q: Fraction):
    """The result word of an exact 24-bit result value, or OVERFLOW."""
    if q == 0 or abs(q) < Fraction(2) ** -126:
        return 0
    if abs(q) >= Fraction(2) ** 128:
        return OVERFLOW
    return int(arith.words(float(q))[0])


def model_mul(a: int, b: int):
    return word_of(truncate24(frac_of(a) * frac_of(b)))


def model_add(a: int, b: int):
    x, y = frac_of(a), frac_of(b)
    if x == 0:
        return word_of(y)
    if y == 0:
        return word_of(x)
    big, small = (x, y) if abs(x) >= abs(y) else (y, x)
    aligned = truncate(small, Fraction(2) ** (exponent(big) - 23))
    return word_of(truncate24(big + aligned))


def run(fn, a: int, b: int):
    try:
        return fn(a, b)
    except ArithmeticOverflow:
        return OVERFLOW


def implementations(kind: str):
    """Every implementation of one operation as a function of two words."""
    vec = arith.au_add if kind == "add" else arith.mu_mul
    scalar = arith.au_add_word if kind == "add" else arith.mu_mul_word
    value = arith.au_add_value if kind == "add" else arith.mu_mul_value
    f64 = arith.au_add_f64 if kind == "add" else arith.mu_mul_f64

    def via_value(a, b):
        # the simulator holds a word with exponent field 255 as a non-float object, so the
        # inlined code raises TypeError on it (docs/simulator.md, "Fast engine")
        def operand(w):
            return object() if (w >> 23) & 0xFF == 0xFF else arith.word_value(w)
        try:
            return arith.value_word(value(operand(a), operand(b)))
        except TypeError:
            raise ArithmeticOverflow("exponent field 255") from None

    def via_f64(a, b):
        r = f64(arith.values([a]), arith.values([b]))
        return int(arith.f64_words(r)[0])

    return {
        "vectorised": lambda a, b: int(vec(a, b)[0]),
        "scalar word": scalar,
        "inlined value": via_value,
        "float64 arrays": via_f64,
    }


def word(sign: int, exp: int, frac: int) -> int:
    return (sign << 31) | (exp << 23) | frac


fracs = st.one_of(st.integers(0, 0x7FFFFF), st.sampled_from([0, 1, 0x400000, 0x7FFFFF]))
exps = st.one_of(st.integers(0, 254), st.sampled_from([0, 1, 2, 63, 64, 126, 127, 191, 254]))
any_word = st.builds(word, st.integers(0, 1), exps, fracs)


@st.composite
def related_pair(draw):
    """Operand pairs that stress the rules: near-cancellation (same exponent or one apart,
    close fractions), exponent gaps around and past 24, tiny and huge exponents."""
    a = draw(any_word)
    ea = (a >> 23) & 0xFF
    gap = draw(st.one_of(st.integers(-2, 2), st.integers(-30, 30), st.sampled_from(
        [-25, -24, -23, 23, 24, 25])))
    eb = min(254, max(0, ea + gap))
    near = (a & 0x7FFFFF) + draw(st.integers(-3, 3))
    fb = draw(st.one_of(st.just(near % 0x800000), fracs))
    sign = draw(st.integers(0, 1))
    pair = (a, word(sign, eb, fb))
    return pair if draw(st.booleans()) else pair[::-1]


pairs = st.one_of(st.tuples(any_word, any_word), related_pair())
SETTINGS = settings(max_examples=400, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.parametrize("kind", ["add", "mul"])
@SETTINGS
@given(pair=pairs)
def test_every_implementation_matches_the_rational_model(kind, pair):
    a, b = pair
    want = (model_add if kind == "add" else model_mul)(a, b)
    for name, fn in implementations(kind).items():
        assert run(fn, a, b) == want, (name, hex(a), hex(b))


@pytest.mark.parametrize("kind", ["add", "mul"])
def test_vectorised_and_float64_agree_on_random_arrays(kind):
    rng = np.random.default_rng(7)
    a = rng.integers(0, 2**32, 20000, dtype=np.uint64).astype(np.uint32)
    b = rng.integers(0, 2**32, 20000, dtype=np.uint64).astype(np.uint32)
    b[:10000] = (a[:10000] & 0xFF800000) ^ (b[:10000] & 0x807FFFFF)  # same exponent
    keep = ((a >> 23) & 0xFF > 70) & ((a >> 23) & 0xFF < 185)
    keep &= ((b >> 23) & 0xFF > 70) & ((b >> 23) & 0xFF < 185)
    a, b = a[keep], b[keep]
    vec = arith.au_add if kind == "add" else arith.mu_mul
    f64 = arith.au_add_f64 if kind == "add" else arith.mu_mul_f64
    scalar = arith.au_add_word if kind == "add" else arith.mu_mul_word
    want = vec(a, b)
    got = arith.f64_words(f64(arith.values(a), arith.values(b)))
    np.testing.assert_array_equal(got, want)
    assert [scalar(int(x), int(y)) for x, y in zip(a[:2000], b[:2000], strict=True)] == list(
        want[:2000])


def test_documented_cases():
    one, two = 0x3F800000, 0x40000000
    assert arith.au_add_word(one, one) == two
    assert arith.au_add_word(one, one | 1 << 31) == 0  # exact cancellation gives +0
    junk_zero = 0x80123456  # exponent 0: zero whatever the sign and fraction
    assert arith.au_add_word(junk_zero, one) == one
    assert arith.mu_mul_word(junk_zero, one) == 0
    # no guard bits: 1 - 1.5 * 2^-24 aligns the small operand to zero first
    small = int(arith.words(1.5 * 2.0**-24)[0])
    assert arith.au_add_word(one, small | 1 << 31) == one
    # truncation, not rounding: (1 + 2^-23)^2 = 1 + 2^-22 + 2^-46 -> 1 + 2^-22
    x = one | 1
    assert arith.mu_mul_word(x, x) == one | 2
    tiny = int(arith.words(2.0**-100)[0])
    assert arith.mu_mul_word(tiny, tiny) == 0  # underflow to +0
    big = int(arith.words(2.0**100)[0])
    with pytest.raises(ArithmeticOverflow, match="overflows"):
        arith.mu_mul_word(big, big)


@pytest.mark.parametrize("kind", ["add", "mul"])
@pytest.mark.parametrize("bad", [0x7F800000, 0xFF800000, 0x7FC00001])
def test_exponent_255_operand_faults_everywhere(kind, bad):
    one = 0x3F800000
    for name, fn in implementations(kind).items():
        for a, b in ((bad, one), (one, bad), (bad, 0)):
            assert run(fn, a, b) == OVERFLOW, name


def test_word_value_round_trip():
    for w in (0, 0x3F800000, 0xBF800000, 0x00800000, 0x7F7FFFFF, 0xFF7FFFFF):
        assert arith.value_word(arith.word_value(w)) == w
    assert arith.word_value(0x80000001) == 0.0


def test_ieee_switch_rounds_to_nearest():
    one = 0x3F800000
    x = one | 1
    # (1 + 2^-23)^2 = 1 + 2^-22 + 2^-46: truncation drops 2^-46, round-to-nearest too
    assert arith.mu_mul_word(x, x, ieee=True) == one | 2
    three_quarters_ulp = int(arith.words(0.75 * 2.0**-23)[0])
    # 1 + 0.75 ulp: APAC truncates to 1, IEEE rounds up to 1 + ulp
    assert arith.au_add_word(one, three_quarters_ulp) == one
    assert arith.au_add_word(one, three_quarters_ulp, ieee=True) == one | 1
    a = np.array([one, 0x40490FDB], dtype=np.uint32)
    b = np.array([three_quarters_ulp, 0x402DF854], dtype=np.uint32)
    want = (a.view(np.float32) * b.view(np.float32)).view(np.uint32)
    np.testing.assert_array_equal(arith.mu_mul(a, b, ieee=True), want)
    big = int(arith.words(3e38)[0])
    with pytest.raises(ArithmeticOverflow):
        arith.au_add_word(big, big, ieee=True)
