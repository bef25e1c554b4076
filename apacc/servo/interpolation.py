"""The chip's side of the interpolation: difference tables from the host's words and their
forward differencing, one add per table entry and tick (docs/servo.md, "Interpolation").

The paper's APAC "performs realtime interpolation between set points from the host"
(Abstract).  Per set point and joint the host sends the cubic q(n) = a + b n + c n^2 + d n^3
in ticks n (apacc/servo/trajectory.py).  The chip then needs q_d, qd_d and qdd_d every tick
for the control law (Eq. 13).  In forward differences (step 1 tick, h = tick seconds):

    q   : q_0 = a,          dq_0 = b + c + d,         d2q_0 = 2c + 6d,   d3q = 6d
    qd  : v_0 = b / h,      dv_0 = (2c + 3d) / h,     d2v   = 6d / h
    qdd : acc_0 = 2c / h^2, dacc = 6d / h^2

`setup_oplist(tick)` builds these nine start values (7 multiplies and 5 adds per joint, once
per set point); `TICK_UPDATE` advances them by one tick with 6 adds and no multiply:

    q += dq;  dq += d2q;  d2q += d3q;  v += dv;  dv += d2v;  acc += dacc

The values before the update are the tick's (q_d, qd_d, qdd_d).  `closed_form_oplist(tick)`
is the alternative that costs multiplies every tick (Horner in n), kept for comparison.

Each is evaluated in float64 and in APAC arithmetic (`interpolate_float64`,
`interpolate_apac`); `drift_bound` bounds how far the APAC's truncating adds can carry the
recurrence from its start values over one segment.
"""

from __future__ import annotations

from math import comb

import numpy as np

from apacc import arith
from apacc.servo.oplist import OpList, OpListBuilder

COEFFICIENTS = ("a", "b", "c", "d")
TABLE = ("q", "dq", "d2q", "d3q", "v", "dv", "d2v", "acc", "dacc")
OUTPUTS = ("q", "v", "acc")
# The chains of the recurrence: each entry gets the next one added every tick.
CHAINS = (("q", "dq", "d2q", "d3q"), ("v", "dv", "d2v"), ("acc", "dacc"))
_MIN_NORMAL = 2.0**-126


def setup_oplist(tick: float) -> OpList:
    """The nine difference-table start values from (a, b, c, d), for a tick of `tick` s.

    Outputs in TABLE order; the first is the input `a` itself (q_0 = a costs nothing)."""
    h = float(tick)
    b = OpListBuilder(COEFFICIENTS)
    b.mul("d", 6.0, out="d3q")
    b.add("b", "c", out="b_plus_c")
    b.add("b_plus_c", "d", out="dq")
    b.add("c", "c", out="two_c")
    b.add("two_c", "d3q", out="d2q")
    b.mul("b", 1.0 / h, out="v")
    b.mul("c", 2.0 / h, out="dv_c")
    b.mul("d", 3.0 / h, out="dv_d")
    b.add("dv_c", "dv_d", out="dv")
    b.mul("d", 6.0 / h, out="d2v")
    b.mul("c", 2.0 / h**2, out="acc")
    b.mul("d", 6.0 / h**2, out="dacc")
    return b.build(("a",) + TABLE[1:])


def _tick_update() -> OpList:
    b = OpListBuilder(TABLE)
    for chain in CHAINS:
        for entry, increment in zip(chain[:-1], chain[1:], strict=True):
            b.add(entry, increment, out=f"{entry}_next")
    return b.build(tuple(f"{entry}_next" for chain in CHAINS for entry in chain[:-1]))


TICK_UPDATE = _tick_update()


def closed_form_oplist(tick: float) -> OpList:
    """q, v, acc at tick n straight from (a, b, c, d) and the word n: Horner in n,
    7 multiplies and 7 adds per joint and tick."""
    b = OpListBuilder(COEFFICIENTS + ("n",))
    b.mul("d", "n", out="dn")
    b.add("c", "dn", out="c_dn")
    b.mul("c_dn", "n", out="c_dn_n")
    b.add("b", "c_dn_n", out="b_rest")
    b.mul("b_rest", "n", out="q_rest")
    b.add("a", "q_rest", out="q")
    b.mul("dn", 3.0, out="three_dn")
    b.add("c", "c", out="two_c")
    b.add("two_c", "three_dn", out="v_inner")
    b.mul("v_inner", "n", out="v_inner_n")
    b.add("b", "v_inner_n", out="v_ticks")
    b.mul("v_ticks", 1.0 / tick, out="v")
    b.add("v_inner", "three_dn", out="acc_ticks")
    b.mul("acc_ticks", 1.0 / tick**2, out="acc")
    return b.build(OUTPUTS)


def interpolate_float64(coeffs: np.ndarray, tick: float, ticks_per_segment: int):
    """(q_d, qd_d, qdd_d), each (K * N, joints) float64, by the forward-difference recurrence
    in float64 from (K, joints, 4) segment coefficients."""
    return _interpolate(
        setup_oplist(tick).run_float64(_columns(coeffs)),
        TICK_UPDATE.run_float64,
        ticks_per_segment,
    )


def interpolate_apac(words: np.ndarray, tick: float, ticks_per_segment: int, ieee: bool = False):
    """(q_d, qd_d, qdd_d), each (K * N, joints) uint32 words, as the chip computes them from
    the host's (K, joints, 4) words: setup once per segment, then N - 1 tick updates."""
    words = np.asarray(words, dtype=np.uint32)
    return _interpolate(
        setup_oplist(tick).run_apac(_columns(words), ieee=ieee),
        lambda state: TICK_UPDATE.run_apac(state, ieee=ieee),
        ticks_per_segment,
    )


def drift_bound(words: np.ndarray, tick: float, ticks_per_segment: int):
    """Bound on |APAC - exact| of (q_d, qd_d, qdd_d) over each segment of the host's
    (K, joints, 4) `words`, (K, joints) each; exact = the cubic of the words' values.

    Over a segment each chain of the recurrence is x_{n+1} = A x_n, A the matrix with ones
    on its diagonal and first superdiagonal.  An AU add errs by less than the unit in the
    last place of its larger operand (alignment) plus that of its result (truncation), or
    by a flushed result below 2^-126, so entry i of a chain picks up less than
    E_i = 2 ulp(max |entry i|, |entry i+1|) + 2^-126 per tick.
    A^p has the binomial entries C(p, j - i), so the first entry's error after n ticks is
    below  sum_j C(n, j) e0_j + sum_j C(n, j + 1) E_j,  where e0 are the errors of the start
    values as the chip's setup computes them (measured against float64 from the same words).
    Evaluated at the last tick n = N - 1, with magnitudes from the float64 run (+1e-6)."""
    words = np.asarray(words, dtype=np.uint32)
    sent = arith.values(words)
    setup = setup_oplist(tick)
    state = _table(setup.run_float64(_columns(sent)))
    on_chip = _table(setup.run_apac(_columns(words)))
    start_error = {name: np.abs(arith.values(on_chip[name]) - state[name]) for name in TABLE}
    steps = ticks_per_segment - 1
    peak = {name: np.abs(value) for name, value in state.items()}
    for _ in range(steps):
        state.update(_advance(state, TICK_UPDATE.run_float64(state)))
        for name in TABLE:
            peak[name] = np.maximum(peak[name], np.abs(state[name]))
    bounds = []
    for chain in CHAINS:
        total = np.zeros_like(sent[..., 0])
        for j, entry in enumerate(chain):
            total = total + comb(steps, j) * start_error[entry]
            if j + 1 < len(chain):
                larger = np.maximum(peak[entry], peak[chain[j + 1]]) * (1.0 + 1e-6)
                total = total + comb(steps, j + 1) * (2.0 * _ulp(larger) + _MIN_NORMAL)
        bounds.append(total)
    return tuple(bounds)


def _ulp(x: np.ndarray) -> np.ndarray:
    """Unit in the last place of a float32 of magnitude x (24-bit significand)."""
    exponent = np.floor(np.log2(np.maximum(x, _MIN_NORMAL)))
    return np.ldexp(1.0, exponent.astype(np.int64) - 23)


def _columns(table: np.ndarray) -> dict[str, np.ndarray]:
    return {name: table[..., i] for i, name in enumerate(COEFFICIENTS)}


def _advance(state: dict, updated: dict) -> dict:
    return {name.removesuffix("_next"): value for name, value in updated.items()}


def _table(setup: dict) -> dict:
    """The setup outputs under their TABLE names (they come in TABLE order)."""
    return dict(zip(TABLE, setup.values(), strict=True))


def _interpolate(setup: dict, update, ticks_per_segment: int):
    """Run the tick loop on every segment at once; stack the per-tick outputs."""
    state = _table(setup)
    rows: dict[str, list[np.ndarray]] = {name: [] for name in OUTPUTS}
    for n in range(ticks_per_segment):
        for name in OUTPUTS:
            rows[name].append(state[name])
        if n + 1 < ticks_per_segment:
            state.update(_advance(state, update(state)))
    out = []
    for name in OUTPUTS:
        per_tick = np.stack(rows[name], axis=1)  # (K, N, joints)
        out.append(per_tick.reshape(-1, per_tick.shape[-1]))
    return tuple(out)
