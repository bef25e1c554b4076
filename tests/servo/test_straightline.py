"""Straight-line code from traced scalar computations (apacc/servo/straightline.py)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.servo.straightline import Trace

numbers = st.floats(-1e6, 1e6, allow_nan=False)


def _poly(x, y):
    """A computation mixing folded constants, repeated subexpressions and division."""
    k = 2.0 * 0.5  # computed at trace time: 1.0
    u = (x * k + 0.0) * y - 0.0 * x
    return (u + x * y) / (1.0 + y * y), -(u * -1.0), (0.0 - x) + u / 1.0, 3.0 * u


def _compiled(function, arity: int):
    trace = Trace()
    args = [trace.input(f"a{i}") for i in range(arity)]
    results = function(*args)
    return trace, trace.compile("f", [f"a{i}" for i in range(arity)], results, {})


@settings(max_examples=200, deadline=None)
@given(x=numbers, y=numbers)
def test_generated_code_returns_what_the_floats_give(x, y):
    _, f = _compiled(_poly, 2)
    assert f(x, y) == _poly(x, y)  # the same operations in the same order: bit for bit


def test_exact_identities_and_repeats_are_not_emitted():
    trace, _ = _compiled(_poly, 2)
    # u = x * y (x * 1.0, + 0.0 and - 0.0 * x folded), shared by u + x * y; -(u * -1.0) is u
    assert trace.lines == ["t0 = a0 * a1", "t1 = t0 + t0", "t2 = a1 * a1", "t3 = 1.0 + t2",
                           "t4 = t1 / t3", "t5 = -t0", "t6 = -a0", "t7 = t0 - a0",
                           "t8 = 3.0 * t0"]
    assert trace.emitted == 7  # -(-u) is u and (-x) + u is u - x: t5, t6 are not needed


def _signs(x, y):
    """Negations that move into constants or turn an operation around."""
    nx, ny = -x, -(y * 2.5)
    return (nx * 3.0, ny + x, nx + y, x - ny, nx * ny, nx / 4.0, -ny, (-(x * y)) - nx)


@settings(max_examples=200, deadline=None)
@given(x=numbers, y=numbers)
def test_moved_negations_give_the_same_floats(x, y):
    trace, f = _compiled(_signs, 2)
    assert f(x, y) == _signs(x, y)
    # one negation is left (-x, in (-x)(-(2.5 y)) = (-x)(y -2.5)); -(x y) - (-x) is x - x y
    assert [line for line in trace.lines if " = -" in line] == ["t0 = -a0", "t10 = -t9"]
    assert trace.lines[-1] == "t11 = a0 - t9" and trace.emitted == 11

def test_commutative_operations_are_shared_in_either_order():
    trace = Trace()
    a, b = trace.input("a"), trace.input("b")
    assert (a * b) is (b * a) and (a + b) is (b + a)
    assert (a - b) is not (b - a)
    assert len(trace.lines) == 4


def test_calls_and_constants():
    trace = Trace()
    x = trace.input("x")
    y = trace.call("_sin", x)
    f = trace.compile("g", ["x"], [y * 2.5, 1.0], {"_sin": math.sin})
    assert f(0.3) == (math.sin(0.3) * 2.5, 1.0)
    with pytest.raises(ValueError, match="not finite"):
        trace.compile("h", ["x"], [x * math.inf], {})


def test_a_long_chain_of_single_uses_compiles():
    """Values used once are written into their user, but never nested past the parser."""
    trace = Trace()
    x = trace.input("x")
    total = x
    for k in range(1000):
        total = total * 1.0001 + float(k)
    f = trace.compile("chain", ["x"], [total], {})
    expected = 0.5
    for k in range(1000):
        expected = expected * 1.0001 + float(k)
    assert f(0.5) == (expected,)
    with pytest.raises(ValueError, match="cannot name an input"):
        trace.input("t3")
