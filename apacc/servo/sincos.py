"""sin and cos of a measured joint angle on the APAC, with adds and multiplies only
(docs/servo.md, "sin and cos on the chip").

The encoders reach the APAC directly (the paper, "Overall System Configuration"), so the
chip itself turns each measured q into the c_i, s_i of Eqs. 3-9.  The APAC can only add and
multiply (no compare, no float-to-int), so the method is branch-free:

1. Range reduction by pi.  k = round(q / pi) is formed with the AU's truncation: for z > 0,
   (z + 2^23) keeps floor(z) (the aligned operand is truncated at the unit place, exactly),
   so with z = q / pi + (K + 1/2) the word t = z + 2^23 holds 2^23 + floor(z) and
   k = t - (2^23 + K) = round(q / pi) in {-K .. K} (K = 2: |q| < 2.5 pi).
   r = (q - k C1) - k C2 with pi = C1 + C2 and C1 of 16 significant bits (Cody-Waite), so
   k C1 and, where it matters, q - k C1 are exact; |r| <= pi/2 (plus a hair at the
   rounding boundaries, which the fit interval covers).
2. The sign sigma = (-1)^k from the parity of t: (t + 2^24) drops t's last bit (the aligned
   operand is truncated at 2 there), so (t + 2^24) - 2^24 - t = -b with b = k mod 2, and
   sigma = 1 - 2b.  The only multiply is t * -1 (no subtract on the AU).
3. sin r = r P(r^2), cos r = Q(r^2): degree-4 polynomials in r^2 fitted by weighted least
   squares on Chebyshev nodes of |r| <= pi/2 (1 + 1e-3) (near-minimax, absolute error),
   with float32 coefficients (constant terms exactly 1), evaluated by Horner.
4. s = P(r^2) (sigma r), c = sigma Q(r^2) (sin(r + k pi) = (-1)^k sin r, likewise cos).

Everything a joint's dynamics compute waits for its c and s, so this chain is the fill of
every program that forms them on the chip.  sigma is ready long before the polynomials,
so sigma r is formed while they are evaluated: s is readable 86 cycles after the IB read
of q, as c is, with the same ops as (r P(r^2)) sigma, which took 91.  (Estrin's scheme for P
and Q would take 71 cycles for one more multiply, u^2; the capacity programs keep their MU
the busier unit, and it made six of the seven on-chip ones tried longer.)

`SINCOS` is that op sequence (an `OpList`, input "q", outputs "c" and "s"); `sincos_apac`
runs it bit for bit as the chip does; `sincos_float64` is the same method in float64
(numpy floor in place of the truncation trick), whose error is the approximation error alone.

The range reduction *needs* the APAC's truncating adds: in float64 (or with the additive
constants folded together by a compiler pass) the same ops do not round k.  `SINCOS` is
therefore marked `apac_only`.
"""

from __future__ import annotations

import math

import numpy as np

from apacc.servo.oplist import OpList, OpListBuilder

SIN_DEGREE = 4
COS_DEGREE = 4
K_MAX = 2
Q_RANGE = 2.0 * math.pi
FIT_HALF_WIDTH = 0.5 * math.pi * (1.0 + 1e-3)
FIT_NODES = 2000
C1 = math.ldexp(math.floor(math.ldexp(math.pi, 14)), -14)
C2 = float(np.float32(math.pi - C1))
_UNIT_MAGIC = 2.0**23
_PARITY_MAGIC = 2.0**24


def _fit_coefficients() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(P, Q) coefficients in powers of r^2, lowest first, each a float32 value.

    sin r is fitted as r P(r^2) and cos r as Q(r^2), in absolute error, by least squares on
    FIT_NODES Chebyshev nodes of [0, FIT_HALF_WIDTH].  The constant terms are fixed at 1;
    the others are found from the lowest power up, each rounded to float32 before the
    higher ones are refitted to what the rounding left (so the float32 coefficients stay
    near-minimax)."""
    k = np.arange(FIT_NODES)
    r = FIT_HALF_WIDTH * (0.5 + 0.5 * np.cos(np.pi * (k + 0.5) / FIT_NODES))
    u = r * r
    sin_fit = _fit_rounded(np.sin(r), u, r, SIN_DEGREE)
    return sin_fit, _fit_rounded(np.cos(r), u, np.ones_like(r), COS_DEGREE)


def _fit_rounded(
    target: np.ndarray, u: np.ndarray, factor: np.ndarray, degree: int
) -> tuple[float, ...]:
    """Coefficients c_0 = 1, c_1 .. c_degree of target ~ factor * sum c_j u^j (see above)."""
    coeffs = [1.0]
    for first in range(1, degree + 1):
        done = factor * np.polynomial.polynomial.polyval(u, coeffs)
        basis = factor[:, None] * np.vander(u, degree + 1, increasing=True)[:, first:]
        solution = np.linalg.lstsq(basis, target - done, rcond=None)[0]
        coeffs.append(float(np.float32(solution[0])))
    return tuple(coeffs)


SIN_COEFFS, COS_COEFFS = _fit_coefficients()


def _horner(b: OpListBuilder, coeffs: tuple[float, ...], u: str, tag: str) -> str:
    """coeffs[0] + u (coeffs[1] + u (...)): one multiply and one add per degree."""
    acc: str | float = coeffs[-1]
    for degree in range(len(coeffs) - 2, -1, -1):
        product = b.mul(acc, u, out=f"{tag}_m{degree}")
        acc = b.add(product, coeffs[degree], out=f"{tag}_a{degree}")
    return str(acc)


def _build() -> OpList:
    b = OpListBuilder(("q",))
    b.mul("q", 1.0 / math.pi, out="y")
    b.add("y", K_MAX + 0.5, out="z")
    b.add("z", _UNIT_MAGIC, out="t")
    b.add("t", -(_UNIT_MAGIC + K_MAX), out="k")
    b.mul("k", -C1, out="kc1")
    b.add("q", "kc1", out="r1")
    b.mul("k", -C2, out="kc2")
    b.add("r1", "kc2", out="r")
    b.mul("t", -1.0, out="t_neg")
    b.add("t", _PARITY_MAGIC, out="t_even_high")
    b.add("t_even_high", -_PARITY_MAGIC, out="t_even")
    b.add("t_even", "t_neg", out="minus_b")
    b.add("minus_b", "minus_b", out="minus_2b")
    b.add("minus_2b", 1.0, out="sigma")
    b.mul("r", "r", out="u")
    b.mul("r", "sigma", out="r_sigma")
    sin_over_r = _horner(b, SIN_COEFFS, "u", "sin")
    cos_r = _horner(b, COS_COEFFS, "u", "cos")
    b.mul(sin_over_r, "r_sigma", out="s")
    b.mul(cos_r, "sigma", out="c")
    return b.build(("c", "s"), apac_only=True)


SINCOS = _build()


def sincos_apac(q_words) -> tuple[np.ndarray, np.ndarray]:
    """(cos, sin) result words of measured-angle words `q_words`, bit for bit as the chip
    computes them (`SINCOS` in APAC arithmetic).  Accurate for |q| <= Q_RANGE.

    There is no `ieee` variant: round-to-nearest adds round z instead of flooring it, so
    the range reduction picks the wrong k (docs/servo.md, "sin and cos on the chip")."""
    out = SINCOS.run_apac({"q": np.asarray(q_words, dtype=np.uint32)})
    return out["c"], out["s"]


def sincos_float64(q) -> tuple[np.ndarray, np.ndarray]:
    """(cos, sin) of `q` by the same method in float64: the approximation error alone."""
    q = np.asarray(q, dtype=np.float64)
    k = np.floor(q / math.pi + 0.5)
    r = (q - k * C1) - k * C2
    sigma = 1.0 - 2.0 * np.mod(k, 2.0)
    u = r * r
    sin_r = r * np.polynomial.polynomial.polyval(u, SIN_COEFFS)
    cos_r = np.polynomial.polynomial.polyval(u, COS_COEFFS)
    return sigma * cos_r, sigma * sin_r
