"""Averages over the impact measure of Eq. (g) by quadrature, for any integrand in ``mu``.

The endpoint singularities of Eq. (g) are removed by substitution:
``mu = x^2`` on ``[0, 1/2]`` (weight ``2 C (1 - x^2)^((d-3)/2) dx``) and
``1 - mu = w^(2/(d-1))`` on ``[1/2, 1]`` (weight ``2 C/(d-1) mu^(-1/2) dw``);
what is left (a rate weight ``mu^(lam/2)``, an angle law ``w(mu)``) is for
tanh-sinh quadrature, which tolerates integrable endpoint powers.  In one
dimension every impact is head-on (``mu = 1``).

Each quadrature is verified by its own error estimate (the difference of the
last two tanh-sinh levels) against ``10^(3 - dps)``; where it fails (a kink,
a peak narrower than the nodes resolve) the interval is split into 16 pieces,
and if that fails too :class:`~cascade_theory.core.precision.VerificationError` is
raised rather than an inaccurate average returned.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import mpmath

from ..core.precision import VerificationError, to_mpf

__all__ = ["impact_average_mp"]


def impact_average_mp(g: Callable, d: Fraction, power: object = 0) -> mpmath.mpf:
    """``<mu^power g(mu)>`` over Eq. (g) at the current mpmath precision (``g(1)`` in 1D).

    ``power > -1/2`` (a rate weight ``lam/2``, an angle law ``mu^k``) is taken
    into the substitution ``mu = t^(1/e)``, ``e = power + 1/2``, on ``[0, 1/2]``,
    which turns ``mu^(power - 1/2) dmu`` into ``dt/e``: the strong endpoint
    power of soft potentials (``lam -> -1``) never reaches the quadrature.

    Examples
    --------
    >>> import mpmath
    >>> from fractions import Fraction
    >>> print(mpmath.nstr(impact_average_mp(lambda mu: mu, Fraction(3)), 15))  # <cos^2> = 1/3
    0.333333333333333
    >>> print(mpmath.nstr(impact_average_mp(lambda mu: 1, Fraction(3), "-0.25"), 15))  # 1/(1/2)
    2.0
    """
    one = mpmath.mpf(1)
    if d == 1:
        return mpmath.mpf(g(one))
    a = to_mpf(Fraction(power)) if not isinstance(power, mpmath.mpf) else power
    d_ = to_mpf(Fraction(d))
    C = 1 / mpmath.beta(one / 2, (d_ - 1) / 2)  # Eq. (g)
    e = a + one / 2
    k = 2 / (d_ - 1)
    w_max = mpmath.mpf(2) ** (-1 / k)

    def low_part(t):  # mu = t^(1/e): mu^(a - 1/2) dmu = dt / e
        mu = t ** (1 / e)
        return (1 - mu) ** ((d_ - 3) / 2) * g(mu) / e

    def high_part(w):  # 1 - mu = w^k: (1 - mu)^((d-3)/2) dmu = k dw
        mu = 1 - w**k
        return k * mu ** (a - one / 2) * g(mu)

    low = _quad_verified(low_part, mpmath.mpf(2) ** (-e))
    high = _quad_verified(high_part, w_max)
    return C * (low + high)


def _quad_verified(f: Callable, top: mpmath.mpf) -> mpmath.mpf:
    """``int_0^top f`` by tanh-sinh, checked by its error estimate (split once if needed)."""
    tol = mpmath.mpf(10) ** (3 - mpmath.mp.dps)
    err = None
    for pieces in (1, 16):
        value, err = mpmath.quad(f, mpmath.linspace(0, top, pieces + 1), error=True)
        if err <= tol * max(1, abs(value)):
            return value
    raise VerificationError(
        f"impact average not verified: quadrature error estimate {mpmath.nstr(err, 3)} "
        f"above {mpmath.nstr(tol, 3)} at {mpmath.mp.dps} digits (a kink or a narrow peak "
        "in the integrand)"
    )
