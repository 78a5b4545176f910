"""Ledger entries for Sec. III (an exact solution): the Lorentzian and the divergences.

The divergences of the stationary states are also stated in Sec. VIII.
"""

from __future__ import annotations

import mpmath

from .base import Claim, claim
from .rules import holds_status

__all__: list[str] = []


def _fourier_gap() -> mpmath.mpf:
    """Largest gap between the Fourier integral of the Lorentzian and exp(-v0 k)."""
    worst = mpmath.mpf(0)
    with mpmath.workdps(20):
        v0n = mpmath.mpf("0.055")  # the paper's Fig. (lorentz)
        for kk in (mpmath.mpf(1), mpmath.mpf(10), mpmath.mpf(40)):

            def f(x, kk=kk):
                return mpmath.cos(kk * x) / (mpmath.pi * v0n * (1 + (x / v0n) ** 2))

            value = 2 * mpmath.quadosc(f, [0, mpmath.inf], omega=kk)
            worst = max(worst, abs(value - mpmath.exp(-v0n * kk)))
    return worst


@claim("lorentzian-fixed-point", "III")
def _lorentzian() -> Claim:
    import sympy as S  # noqa: N812

    k, v0, p = S.symbols("k v_0 p", positive=True)  # F is even in k: k >= 0 suffices
    F = S.exp(-v0 * k)
    fixed = S.simplify(F.subs(k, p * k) * F.subs(k, (1 - p) * k) - F)
    worst = _fourier_gap()  # the inverse transform is the Lorentzian
    ok = fixed == 0 and worst < 1e-12
    gap = mpmath.nstr(worst, 3) if worst else "0 to 20 digits"
    return Claim(
        "lorentzian-fixed-point",
        "III",
        "F(k) = exp(-v0 |k|) solves F(k) = F(pk) F(qk) for all 0 <= p <= 1, p + q = 1; its "
        "inverse Fourier transform is the Lorentzian f(v) = 1/(pi v0 (1 + (v/v0)^2)).",
        None,
        f"F(pk) F(qk) - F(k) = {fixed} (sympy, all p); quadrature of the Fourier integral of "
        f"the Lorentzian against exp(-v0 k) at k = 1, 10, 40: largest gap {gap}",
        holds_status(bool(ok), "not a fixed point, or the transform differs"),
        "sympy; mpmath quadosc",
        "For p = 0 the equation reads F(k) = F(0) F(k): every normalised F is stationary, the "
        "1D elastic anomaly the paper mentions.",
    )


@claim("divergences", "III")
def _divergences() -> Claim:
    from ..driven.exponent import sigma

    rows = []
    finite_energy, infinite_energy, dissipation_ok = [], [], True
    for d, lam, name in (
        (1, 0, "1D Maxwell"),
        (2, 0, "2D Maxwell"),
        (2, 1, "2D hard spheres"),
        (3, 1, "3D hard spheres"),
    ):
        s = sigma(d, lam, 0, digits=15)
        energy_finite = s > d + 2  # int^oo v^(d+1) v^-sigma dv
        dissipation_finite = s > d + 2 + lam  # int^oo v^(d+1+lam) v^-sigma dv
        dissipation_ok = dissipation_ok and not dissipation_finite
        (finite_energy if energy_finite else infinite_energy).append(name)
        rows.append(
            f"{name}: sigma = {mpmath.nstr(s, 6)}, energy "
            f"{'finite' if energy_finite else 'infinite'}, dissipation infinite"
        )
    ok = dissipation_ok and bool(finite_energy) and bool(infinite_energy)
    return Claim(
        "divergences",
        "III, VIII",
        "The stationary solutions have an infinite dissipation rate, while the energy density "
        "may be finite or infinite (the 1D Lorentzian: both infinite).",
        None,
        "; ".join(rows) + " (r = 0)",
        holds_status(ok, "a finite dissipation, or the energy always (in)finite"),
        "sigma from Eq. (main) against the convergence conditions sigma > d + 2 (energy) and "
        "sigma > d + 2 + lam (dissipation)",
        "The dissipation diverges for every d > 1, r < 1 because sigma < d + 2 + lam is proved "
        "(sym-bounds-derivation); the energy is finite iff sigma > d + 2.",
    )
