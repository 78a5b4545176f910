"""Ledger entries for Sec. II (inelastic gases): the 1D rule, Haff's law, cited results."""

from __future__ import annotations

from .base import Claim, claim
from .rules import cited_status, holds_status

__all__: list[str] = []


@claim("rule-1d", "II")
def _rule_1d() -> Claim:
    import sympy as S  # noqa: N812

    u1, u2, p = S.symbols("u1 u2 p", real=True)
    q = 1 - p
    v1, v2 = p * u1 + q * u2, p * u2 + q * u1  # Eq. (rule-1d)
    loss = S.factor(S.expand((u1**2 + u2**2 - v1**2 - v2**2) / 2))
    rest = S.simplify((v1 - v2) + (1 - 2 * p) * (u1 - u2))
    momentum = S.simplify(v1 + v2 - u1 - u2)
    pq_max = S.solve(S.diff(p * q, p), p)[0]
    ok = S.simplify(loss - p * q * (u1 - u2) ** 2) == 0 and rest == 0 and momentum == 0
    return Claim(
        "rule-1d",
        "II, Eq. (rule-1d)",
        "v1,2 = p u1,2 + q u2,1 conserves momentum, reverses the relative velocity with factor "
        "r = 1 - 2p and dissipates Delta E = pq (u1 - u2)^2, maximal at r = 0 (p = 1/2).",
        None,
        f"momentum change {momentum}; (v1 - v2) + r (u1 - u2) = {rest}; energy loss "
        f"{loss} (kinetic energy (1/2) v^2); pq is largest at p = {pq_max}",
        holds_status(bool(ok and pq_max == S.Rational(1, 2)), "the sympy identities fail"),
        "sympy",
        "With E = sum v^2 / 2; with E = sum v^2 the loss would be 2 pq (u1 - u2)^2.",
    )


@claim("haff-v0", "II")
def _haff_v0() -> Claim:
    import sympy as S  # noqa: N812

    t = S.Symbol("t", positive=True)
    c, lam, a0 = S.symbols("c lambda a_0", positive=True)
    # the closed form, checked by substitution: it solves the equation and the initial
    # condition, and the solution is unique (the right side is Lipschitz for v0 > 0)
    v0 = a0 * (1 + lam * c * a0**lam * t) ** (-1 / lam)
    solves = S.simplify(v0.diff(t) + c * v0 ** (1 + lam)) == 0 and v0.subs(t, 0) == a0
    late = S.limit(S.log(v0) / S.log(t), t, S.oo)
    lam0 = S.limit(v0, lam, 0)
    ok = solves and S.simplify(late + 1 / lam) == 0 and S.simplify(lam0 - a0 * S.exp(-c * t)) == 0
    return Claim(
        "haff-v0",
        "II, Eq. (haff)",
        "dv0/dt ~ -v0^(1+lam) gives Haff's law v0 ~ t^(-1/lam); exponential decay for lam = 0.",
        None,
        f"v0(t) = {v0} solves dv0/dt = -c v0^(1+lam), v0(0) = a_0 "
        f"(substituted: {'residual 0' if solves else 'a residual'}); "
        f"d ln v0 / d ln t -> {late}; lam -> 0: {lam0}",
        holds_status(bool(ok), "the solution does not decay as t^(-1/lam)"),
        "sympy: the closed form checked by substitution (unique solution), limits",
        "Dimensional analysis (collision rate ~ v0^lam ~ 1/t) gives the same exponent.",
    )


@claim("psi-freely-cooling", "II")
def _psi() -> Claim:
    from .sec8_outlook import psi_claim  # the HCS evidence lives with the Sec. VIII claims

    return psi_claim()


@claim("homogeneity-index", "II")
def _homogeneity() -> Claim:
    return Claim(
        "homogeneity-index",
        "II, Eq. (rate-1d)",
        "For a central potential U(r) ~ r^-nu the homogeneity index is lam = 1 - 2(d-1)/nu; "
        "lam = 1 hard spheres, lam = 0 Maxwell molecules.",
        None,
        "a definition quoted from the cited literature; the toolkit takes lam as a parameter",
        cited_status(None, "a cited definition"),
        "none (a cited result)",
        "Hard spheres are nu -> oo (lam = 1) and Maxwell molecules nu = 2(d-1) (lam = 0), "
        "consistent with the formula.",
    )
