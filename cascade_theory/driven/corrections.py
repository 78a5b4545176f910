"""Finite-range corrections of the driven tail: the spectrum of Eq. (root) and the window.

A tail exponent measured between the typical speed ``v0`` and the injection speed
``V`` is a *local* exponent; it reaches ``sigma`` of Eq. (main) only as
``x = V/v0 -> oo``.  This module derives how fast, for the window of
:mod:`cascade_theory.sim.convergence`, ``[v0 x^(1/4), v0 x^(3/4)]``.

Injection end (the linear cascade, targets at rest).  A line from ``V`` is a
branching random walk in ``y = ln(V/v)``; its occupation solves a renewal
equation whose Laplace transform has the denominator ``1 - Phi(kappa)``,

    Phi(kappa) = <alpha^kappa + beta^kappa>,   Eq. (root) with s -> kappa,

the average over the rate-weighted impact law (``mu`` Beta((lam+1)/2, (d-1)/2), Eq.
(g)).  Continued to complex ``kappa`` (Gamma functions and a 2F1 entire in
``kappa``), ``Phi = 1`` has the real root ``s = sigma - d - lam`` and complex roots
``kappa_k``; each adds to the power law a relative term ``(v/V)^(s - kappa_k)``.  The
nearest root, ``kappa_1``, gives the leading one; at the window's top,
``v = V x^(-1/4)``, it is of order ``x^(-(s - Re kappa_1)/4)``, oscillating with
angular frequency ``Im kappa_1 / 4`` in ``ln x``.

Core (targets that move).  Isotropic targets of speed ``~ v0`` change the rate and
the outcome of a collision at the second order in ``u/v`` (the first averages to
zero over their directions): a relative correction ``(v0/v)^2``, of order
``x^(-1/2)`` at the window's bottom.

Nonlinear gas.  A fast particle meets another fast one with the probability that
a partner is in the tail above the window's bottom, ``(v/v0)^(d - sigma)``: of
order ``x^(-(sigma - d)/4)``.

The leading correction of the gas's local exponent is therefore ``a x^(-w)`` with
``w = min(1/2, (sigma - d)/4, (s - Re kappa_1)/4)`` (:func:`window_exponents`).

One-dimensional r = 0 is a lattice case: ``Phi(kappa) = 2^(1 - kappa)``, every root
has ``Re kappa = s`` and the injection end never fades: a modulation periodic in
``ln v`` with period ``ln 2`` (fitted, not corrected, by the convergence scans).
"""

from __future__ import annotations

import functools
import math

import mpmath

from ..core.params import ParameterError, check_digits
from ..core.precision import VerificationError

__all__ = ["correction_roots", "phi_spectrum", "window_exponents", "zero_count"]


def phi_spectrum(kappa, d, lam, r) -> mpmath.mpc:
    """``Phi(kappa) - 1 = <alpha^kappa + beta^kappa> - 1`` for complex ``kappa`` (Eq. (root)).

    With ``a = (lam+1)/2``, ``b = (d-1)/2`` and ``p = (1 - r)/2``:
    ``<alpha^kappa> = (1-p)^kappa Gamma(a + kappa/2) Gamma(a + b) / (Gamma(a) Gamma(a + b +
    kappa/2))`` and ``<beta^kappa> = 2F1(-kappa/2, a; a + b; 1 - p^2)``, the two sides of
    Eq. (main).  Works at the current mpmath precision.

    Examples
    --------
    >>> import cascade_theory as ct
    >>> s = ct.sigma(2, 1, 0, digits=30) - 3  # the real root
    >>> abs(phi_spectrum(s, 2, 1, 0)) < 1e-14
    True
    """
    kappa = mpmath.mpmathify(kappa)
    p = (1 - mpmath.mpf(r)) / 2  # r = 1 - 2p
    a, b = (mpmath.mpf(lam) + 1) / 2, (mpmath.mpf(d) - 1) / 2
    if b == 0:  # 1D: mu = 1
        return (1 - p) ** kappa + p**kappa - 1
    mean_alpha = (1 - p) ** kappa * mpmath.gammaprod([a + kappa / 2, a + b], [a, a + b + kappa / 2])
    return mean_alpha + mpmath.hyp2f1(-kappa / 2, a, a + b, 1 - p**2) - 1  # Eq. (main)


def zero_count(d, lam, r, box, *, h: float = 0.02) -> int:
    """Zeros of :func:`phi_spectrum` inside ``box = (re_lo, re_hi, im_lo, im_hi)``.

    The argument principle: the winding of ``Phi - 1`` along the box's boundary,
    sampled in steps of at most ``h`` and halved until each step turns the phase by
    less than ``pi/4``.  Raises :class:`VerificationError` if the boundary passes
    within ``1e-8`` of a zero or the winding is not an integer.

    Examples
    --------
    >>> import cascade_theory as ct
    >>> s = float(ct.sigma(2, 1, 0, digits=15)) - 3
    >>> zero_count(2, 1, 0, (s - 0.5, s + 0.5, -0.5, 0.5))  # the real root
    1
    """
    x0, x1, y0, y1 = (mpmath.mpf(v) for v in box)
    corners = [mpmath.mpc(x0, y0), mpmath.mpc(x1, y0), mpmath.mpc(x1, y1), mpmath.mpc(x0, y1)]
    turn = mpmath.mpf(0)
    for k in range(4):
        za, zb = corners[k], corners[(k + 1) % 4]
        base = 1 / mpmath.ceil(abs(zb - za) / h)  # the largest step, as a fraction of the edge
        fa = phi_spectrum(za, d, lam, r)
        t, dt = mpmath.mpf(0), base
        while t < 1:
            dt = min(dt, 1 - t)
            fb = phi_spectrum(za + (t + dt) * (zb - za), d, lam, r)
            if abs(fb) < 1e-8:
                raise VerificationError(f"zero_count: a zero lies on the boundary of {box}")
            step = mpmath.arg(fb / fa)
            if abs(step) > mpmath.pi / 4 and dt > base * 2.0**-30:
                dt /= 2
                continue
            turn += step
            t, fa = t + dt, fb
            dt = min(2 * dt, base)
    count = turn / (2 * mpmath.pi)
    if abs(count - mpmath.nint(count)) > 0.01:  # pragma: no cover - the sampling rule
        raise VerificationError(f"zero_count: winding {count} is not an integer")
    return int(mpmath.nint(count))


def correction_roots(d, lam, r, *, digits: int = 15, im_max: float = 30.0) -> list[mpmath.mpc]:
    """The complex roots of ``Phi(kappa) = 1`` with ``0 < Im kappa < im_max``, nearest first.

    Found by Newton (``mpmath.findroot``) from a grid of starts left of the real root
    ``s`` and verified: each residual is below ``10^-digits`` at ``digits + 10`` digits,
    and the argument principle (:func:`zero_count`) finds no other zero in the box
    between the nearest root and ``s`` (``Re kappa`` from ``Re kappa_1 - 1/4`` to
    ``s - 1/4``, ``1/4 <= Im kappa <= im_max``) than those returned.  Only ``d > 1``
    (1D is the lattice case of the module docstring).

    Examples
    --------
    2D hard spheres, r = 0 (the real root is s = 1.1492...):

    >>> k1 = correction_roots(2, 1, 0)[0]
    >>> print(mpmath.nstr(k1.real, 6), mpmath.nstr(k1.imag, 6))
    -1.03642 8.506
    """
    digits = check_digits(digits)
    if not float(d) > 1:
        raise ParameterError("d", d, "d > 1 (in 1D the roots are a lattice: module docstring)")
    return list(_roots(str(d), str(lam), str(r), digits, float(im_max)))


@functools.lru_cache(maxsize=64)
def _roots(d, lam, r, digits, im_max) -> tuple:
    from .exponent import sigma

    with mpmath.workdps(digits + 10):
        s = sigma(d, lam, str(r), digits=digits + 10) - mpmath.mpf(d) - mpmath.mpf(lam)
        lo = -(mpmath.mpf(lam) + 1) - 3
        rough: list[mpmath.mpc] = []
        with mpmath.workdps(15):  # the search in double-like precision, then each root polished
            for i in range(9):
                for j in range(int(im_max // 2)):
                    start = mpmath.mpc(lo + (s - lo) * i / 8, 1 + 2 * j)
                    try:
                        z = mpmath.findroot(lambda k: phi_spectrum(k, d, lam, r), start)
                    except (ValueError, ZeroDivisionError, mpmath.libmp.NoConvergence):
                        continue  # no convergence from this start
                    if 0.05 < z.imag < im_max and z.real < s - 1e-6:
                        if all(abs(z - w) > 1e-6 for w in rough):
                            rough.append(z)
        found = []
        for z0 in rough:
            z = mpmath.findroot(lambda k: phi_spectrum(k, d, lam, r), z0)
            if abs(phi_spectrum(z, d, lam, r)) < mpmath.mpf(10) ** -digits and abs(z - z0) < 1e-8:
                found.append(z)
        if not found:
            raise VerificationError(f"correction_roots: no complex root found for d={d}")
        found.sort(key=lambda z: -z.real)
        box = (found[0].real - 0.25, s - 0.25, 0.25, im_max)
        inside = [z for z in found if box[0] < z.real < box[1] and box[2] < z.imag < box[3]]
        with mpmath.workdps(15):
            count = zero_count(d, lam, r, box)
        if count != len(inside):
            raise VerificationError(f"correction_roots: a root in {box} was missed")
        with mpmath.workdps(digits):
            return tuple(+z for z in found)


def window_exponents(d, lam, r) -> dict:
    """The exponents ``w`` of the corrections ``x^(-w)`` of the local exponent (module text).

    Returns ``core`` (1/2), ``nonlinear`` ((sigma - d)/4), ``injection``
    ((s - Re kappa_1)/4), ``injection_frequency`` (Im kappa_1 / 4, in ``ln x``),
    ``kappa_1`` and ``leading``, the smallest of the three exponents: the form
    ``sigma_inf + a x^-leading`` of the gas's extrapolation.  1D, r = 0: no injection
    term decays (``injection = 0``, the modulation), and ``leading`` is the smaller of
    ``core`` and ``nonlinear``.

    Examples
    --------
    >>> w = window_exponents(2, 1, 0)
    >>> round(w["nonlinear"], 4), round(w["injection"], 4), w["leading"]
    (0.5373, 0.5464, 0.5)
    """
    from .exponent import sigma

    sig = float(sigma(d, lam, str(r), digits=15))
    out = {"core": 0.5, "nonlinear": (sig - float(d)) / 4}
    if float(d) == 1:
        out.update(injection=0.0, injection_frequency=2 * math.pi / math.log(2) / 4, kappa_1=None)
        out["leading"] = min(out["core"], out["nonlinear"])
        return out
    k1 = correction_roots(d, lam, r)[0]
    s = sig - float(d) - float(lam)
    out.update(
        injection=(s - float(k1.real)) / 4,
        injection_frequency=float(k1.imag) / 4,
        kappa_1=[float(k1.real), float(k1.imag)],
    )
    out["leading"] = min(out["core"], out["nonlinear"], out["injection"])
    return out
