"""Stretching parameters alpha, beta, the quantity M_s and the angular measure.

Sec. IV B of the paper: in a collision of an energetic particle of speed
``u`` with a slow one, the two outgoing speeds are ``alpha u`` and
``beta u`` with (Eq. (sp))

    alpha = (1 - p) mu^(1/2),    beta = [1 - (1 - p^2) mu]^(1/2),

where ``mu = cos^2(theta)`` is the squared cosine of the angle between the
energetic velocity and the impact direction.  The impact direction is
uniform, so ``mu`` has the density of Eq. (g),

    <g> = C int_0^1 g(mu) mu^(-1/2) (1 - mu)^((d-3)/2) dmu,
    C = 1/B(1/2, (d-1)/2),

a Beta(1/2, (d-1)/2) distribution, which tends to a point mass at
``mu = 1`` (head-on collisions) as ``d -> 1``.
"""

from __future__ import annotations

import mpmath

__all__ = ["alpha", "angular_weight", "beta", "m_s"]


def alpha(mu, p):
    """Stretching parameter ``alpha = (1 - p) mu^(1/2)`` (Eq. (sp)).

    Examples
    --------
    >>> import mpmath
    >>> alpha(mpmath.mpf(1), mpmath.mpf(0.5))
    mpf('0.5')
    """
    return (1 - p) * mpmath.sqrt(mu)  # Eq. (sp)


def beta(mu, p):
    """Stretching parameter ``beta = [1 - (1 - p^2) mu]^(1/2)`` (Eq. (sp)).

    Examples
    --------
    >>> import mpmath
    >>> beta(mpmath.mpf(1), mpmath.mpf(0.5))
    mpf('0.5')
    """
    return mpmath.sqrt(1 - (1 - p * p) * mu)  # Eq. (sp)


def m_s(s, mu, p):
    """``M_s(alpha, beta) = alpha^s + beta^s - 1`` (Sec. IV B).

    Examples
    --------
    >>> import mpmath
    >>> m_s(1, mpmath.mpf(1), mpmath.mpf(0.25))  # 1D: p + q - 1 = 0
    mpf('0.0')
    """
    return alpha(mu, p) ** s + beta(mu, p) ** s - 1


def angular_weight(mu, d):
    """Density of ``mu`` for a uniform impact direction in ``d > 1`` (Eq. (g)).

    Normalised: ``int_0^1 angular_weight(mu, d) dmu = 1``.

    Examples
    --------
    >>> import mpmath
    >>> round(float(mpmath.quad(lambda mu: angular_weight(mu, 3), [0, 1])), 8)
    1.0
    """
    d = mpmath.mpf(d)
    C = 1 / mpmath.beta(mpmath.mpf(1) / 2, (d - 1) / 2)  # Eq. (g)
    return C * mu ** (-mpmath.mpf(1) / 2) * (1 - mu) ** ((d - 3) / 2)
