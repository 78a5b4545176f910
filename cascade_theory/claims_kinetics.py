"""Ledger entries for Secs. II, III, VI and VIII.

The 1D rule, Haff's law, the exact Lorentzian, the divergences of the stationary
states and the simulation statements.

The simulation statements are statistical: they are read from
``cascade_theory/data/validation.json``, written by ``cascade-theory validate``
(the reference simulations), and carry their intervals.
"""

from __future__ import annotations

import json
from pathlib import Path

import mpmath

from .claims import Claim, _claim

__all__: list[str] = []

_VALIDATION = Path(__file__).resolve().parent / "data" / "validation.json"


def _validation() -> dict | None:
    try:
        return json.loads(_VALIDATION.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


@_claim("rule-1d")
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
        "agrees" if ok and pq_max == S.Rational(1, 2) else "disagrees",
        "sympy",
        "With E = sum v^2 / 2; with E = sum v^2 the loss would be 2 pq (u1 - u2)^2.",
    )


@_claim("haff-v0")
def _haff_v0() -> Claim:
    import sympy as S  # noqa: N812

    t = S.Symbol("t", positive=True)
    c, lam, a0 = S.symbols("c lambda a_0", positive=True)
    v = S.Function("v")
    sol = S.dsolve(S.Eq(v(t).diff(t), -c * v(t) ** (1 + lam)), v(t), ics={v(0): a0})
    late = S.limit(S.log(sol.rhs) / S.log(t), t, S.oo)
    lam0 = S.limit(sol.rhs, lam, 0)
    ok = S.simplify(late + 1 / lam) == 0 and S.simplify(lam0 - a0 * S.exp(-c * t)) == 0
    return Claim(
        "haff-v0",
        "II, Eq. (haff)",
        "dv0/dt ~ -v0^(1+lam) gives Haff's law v0 ~ t^(-1/lam); exponential decay for lam = 0.",
        None,
        f"dsolve: v0(t) = {sol.rhs}; d ln v0 / d ln t -> {late}; lam -> 0: {lam0}",
        "agrees" if ok else "disagrees",
        "sympy dsolve and limits",
        "Dimensional analysis (collision rate ~ v0^lam ~ 1/t) gives the same exponent.",
    )


@_claim("lorentzian-fixed-point")
def _lorentzian() -> Claim:
    import sympy as S  # noqa: N812

    k, v0, p = S.symbols("k v_0 p", positive=True)  # F is even in k: k >= 0 suffices
    F = S.exp(-v0 * k)
    fixed = S.simplify(F.subs(k, p * k) * F.subs(k, (1 - p) * k) - F)
    # The inverse transform is the Lorentzian: quadrature of int e^(ikv) f(v) dv.
    worst = mpmath.mpf(0)
    with mpmath.workdps(20):
        v0n = mpmath.mpf("0.055")  # the paper's Fig. (lorentz)
        for kk in (mpmath.mpf(1), mpmath.mpf(10), mpmath.mpf(40)):

            def f(x, kk=kk):
                return mpmath.cos(kk * x) / (mpmath.pi * v0n * (1 + (x / v0n) ** 2))

            value = 2 * mpmath.quadosc(f, [0, mpmath.inf], omega=kk)
            worst = max(worst, abs(value - mpmath.exp(-v0n * kk)))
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
        "agrees" if ok else "disagrees",
        "sympy; mpmath quadosc",
        "For p = 0 the equation reads F(k) = F(0) F(k): every normalised F is stationary, the "
        "1D elastic anomaly the paper mentions.",
    )


@_claim("divergences")
def _divergences() -> Claim:
    from .exponent import sigma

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
    ok = dissipation_ok and finite_energy and infinite_energy
    return Claim(
        "divergences",
        "III, VIII",
        "The stationary solutions have an infinite dissipation rate, while the energy density "
        "may be finite or infinite (the 1D Lorentzian: both infinite).",
        None,
        "; ".join(rows) + " (r = 0)",
        "agrees" if ok else "disagrees",
        "sigma from Eq. (main) against the convergence conditions sigma > d + 2 (energy) and "
        "sigma > d + 2 + lam (dissipation)",
        "The dissipation diverges for every d > 1, r < 1 because sigma < d + 2 + lam is proved "
        "(sym-bounds-derivation); the energy is finite iff sigma > d + 2.",
    )


@_claim("psi-freely-cooling")
def _psi() -> Claim:
    return Claim(
        "psi-freely-cooling",
        "II, Eq. (psi)",
        "Homogeneous cooling state: psi(z) ~ exp(-|z|^lam) as |z| -> oo (quoted from refs).",
        None,
        "not recomputed: the nonlinear homogeneous cooling state is not simulated here; the "
        "analogous statement for the cut-off phi is checked in cutoff-tail",
        "unverifiable",
        "none (a result of the cited literature)",
        "A check needs the freely cooling nonlinear gas (the bins model, not built yet).",
    )


def _missing(cid: str, section: str, statement: str, what: str) -> Claim:
    return Claim(cid, section, statement, None, what, "unverifiable", "statistical", "")


def _statistical(cid: str, section: str, statement: str, build) -> Claim:
    data = _validation()
    if data is None:
        return Claim(
            cid,
            section,
            statement,
            None,
            "cascade_theory/data/validation.json not found",
            "unverifiable",
            "reference simulations (cascade-theory validate)",
            "Run cascade-theory validate to produce the simulation results.",
        )
    return build(data)


@_claim("sim-sigma-agreement")
def _sim_sigma() -> Claim:
    statement = (
        "Monte Carlo simulations of completely inelastic Maxwell molecules and hard "
        "spheres in 1D and 2D: the tail exponent agrees excellently with Eq. (main)."
    )

    def build(data):
        rows, ok, missed, worst = [], True, [], 0.0
        for name in (
            "driven-1d-maxwell",
            "driven-1d-hard-spheres",
            "driven-2d-maxwell",
            "driven-2d-hard-spheres",
            "driven-3d-hard-spheres",
        ):
            res = data.get(name)
            if not res or "sigma_estimate" not in res:
                ok = False
                continue
            lo, hi = res["sigma_ci"]
            th = res["sigma_theory"]
            covers = lo <= th <= hi
            ok = ok and covers
            worst = max(worst, abs(res["sigma_estimate"] / th - 1))
            if not covers:
                gap = (lo - th if th < lo else th - hi) / th
                missed.append(f"{name} (by {100 * gap:.2f}% of sigma)")
            rows.append(
                f"{name}: {res['sigma_estimate']:.4f} [{lo:.4f}, {hi:.4f}] vs "
                f"{res['sigma_theory']:.4f}"
            )
        return Claim(
            "sim-sigma-agreement",
            "VI",
            statement,
            None,
            "; ".join(rows),
            "agrees" if ok else "qualified",
            "statistical: nonlinear DSMC (cascade_theory/data/validation.json), 95% intervals",
            f"The largest deviation from Eq. (main) is {100 * worst:.2f}%; "
            + (
                f"the interval misses the theory for {', '.join(missed)}; "
                if missed
                else "every interval covers the theory; "
            )
            + "intervals combine batch means over time blocks with the fit-window "
            "systematic, and the local exponent of the gas drifts slowly towards the theory "
            "as v/v0 grows, so agreement needs a long range between v0 and V.",
        )

    return _statistical("sim-sigma-agreement", "VI", statement, build)


@_claim("sim-lorentzian")
def _sim_lorentz() -> Claim:
    statement = "For 1D Maxwell molecules the simulated velocity distribution is a Lorentzian."

    def build(data):
        lz = data.get("driven-1d-maxwell", {}).get("lorentzian")
        if not lz:
            return _missing("sim-lorentzian", "VI, Fig. (lorentz)", statement, "no fit")
        ok = lz["ks"] < lz["ks_critical_5pct"]
        return Claim(
            "sim-lorentzian",
            "VI, Fig. (lorentz)",
            statement,
            "v0 = 0.055",
            f"v0 = {lz['v0']:.4g}; Kolmogorov-Smirnov distance {lz['ks']:.4f} against the "
            f"fitted Lorentzian (5% critical value {lz['ks_critical_5pct']:.4f}, n = {lz['n']})",
            "agrees" if ok else "disagrees",
            "statistical: DSMC at gamma = 1e-4",
            "v0 depends on gamma (v0 ~ gamma^(1/2) here); the paper's v0 = 0.055 is for an "
            "injection rate it does not state, so that number cannot be compared.",
        )

    return _statistical("sim-lorentzian", "VI, Fig. (lorentz)", statement, build)


@_claim("sim-scales-1d-maxwell")
def _sim_scales_1d() -> Claim:
    statement = (
        "d = 1, lam = 0, gamma = 1e-4: V ~ 1e2 and v0 ~ 1e-2, consistent with "
        "V ~ gamma^(-1/(2-lam)) and v0 ~ gamma^((d+2-sigma)/((sigma-d)(2-lam)))."
    )

    def build(data):
        res = data.get("scaling-gamma-1d-maxwell")
        if not res:
            return _missing("sim-scales-1d-maxwell", "VI", statement, "no scan")
        row = min(res["scan"], key=lambda r: abs(r["rate"] - 1e-4))
        fit, th = res["exponent_fit"], res["exponent_theory"]
        ok = abs(fit["V"] - th["V"]) < 0.1 and abs(fit["v0"] - th["v0"]) < 0.1
        return Claim(
            "sim-scales-1d-maxwell",
            "VI",
            statement,
            "V ~ 1e2, v0 ~ 1e-2",
            f"gamma = {row['rate']:g}: V = {row['V']:.3g}, v0 = {row['v0']:.3g}; exponents in "
            f"gamma over {[r['rate'] for r in res['scan']]}: V {fit['V']:.3f} (theory "
            f"{th['V']:.3f}), v0 {fit['v0']:.3f} (theory {th['v0']:.3f})",
            "qualified" if ok else "disagrees",
            "statistical: DSMC scan in gamma",
            "The exponents agree; the magnitudes carry O(1) prefactors that depend on the "
            "injection protocol (here the award goes to a pair, sharing the energy), so "
            "V ~ 30 rather than 1e2 at gamma = 1e-4 is consistent with the scaling, not with "
            "the printed magnitude taken literally.",
        )

    return _statistical("sim-scales-1d-maxwell", "VI", statement, build)


@_claim("sim-scales-2d-hard-spheres")
def _sim_scales_2d() -> Claim:
    statement = (
        "sigma > d + 2: v0 ~ 1 is set by the initial conditions and "
        "V ~ gamma^(-1/(sigma-d-lam)); d = 2, lam = 1, gamma = 1e-2 gives V ~ 50."
    )

    def build(data):
        res = data.get("scaling-gamma-2d-hard-spheres")
        if not res:
            return _missing("sim-scales-2d-hard-spheres", "VI", statement, "no scan")
        fit, th = res["exponent_fit"], res["exponent_theory"]
        eps = -1 / th["V"] - 1  # sigma - d - 2 for d = 2, lam = 1 (th["V"] = -1/(sigma-d-lam))
        rows = ", ".join(
            f"gamma = {r['rate']:g}: V = {r['V']:.3g}, v0 = {r['v0']:.3g} "
            f"((V/v0)^-(sigma-d-2) = {(r['V'] / r['v0']) ** -eps:.2f})"
            for r in res["scan"]
        )
        return Claim(
            "sim-scales-2d-hard-spheres",
            "VI",
            statement,
            "V ~ 50",
            f"{rows}; fitted exponents V {fit['V']:.3f} (theory {th['V']:.3f}), v0 "
            f"{fit['v0']:.3f} (theory {th['v0']:.3f}); Eq. (bal) slope "
            f"{res['balance_slope']:.3f} (1 if it holds)",
            "qualified",
            "statistical: DSMC scan in gamma",
            "Eq. (bal) holds with the measured V and v0, but v0 is not constant in the "
            f"accessible range. With sigma - d - 2 = {eps:.3f} the tail's share of the energy, "
            "about (1 - (V/v0)^-(sigma-d-2))/(sigma-d-2) in units of v0^2, is still growing: "
            "the factor (V/v0)^-(sigma-d-2) falls below 0.1 only at "
            f"V/v0 = 10^(1/(sigma-d-2)) = {10 ** (1 / eps):.1e}. So v0 falls with gamma and V "
            "grows more slowly than gamma^(-1/(sigma-d-lam)); the asymptotic statement holds "
            "only beyond that range.",
        )

    return _statistical("sim-scales-2d-hard-spheres", "VI", statement, build)


@_claim("sim-cooling-collapse")
def _sim_cooling() -> Claim:
    statement = (
        "Free cooling: f(v, t)/f_s(v) collapses onto phi(v/V(t)) with V(t) decaying by "
        "Haff's law, V ~ t^(-1/lam); the tail of the cooling distribution is exponential."
    )

    def build(data):
        rows, ok = [], True
        for name in (
            "cooling-1d-hard-spheres",
            "cooling-1d-hard-spheres-deterministic",
            "cooling-cascade-hard-spheres",
            "cooling-cascade-lam-half",
        ):
            res = data.get(name)
            if not res:
                ok = False
                continue
            lam = res["scene"]["scene"]["lam"]
            ok = ok and res["collapse_max_deviation"] <= 0.05
            ok = ok and abs(res["cutoff_decay_exponent"] * lam + 1) < 0.1
            rows.append(
                f"{name}: collapse deviation {res['collapse_max_deviation']:.4f}, "
                f"V ~ t^{res['cutoff_decay_exponent']:.3f} (theory {-1 / lam:g}), "
                f"tail rate {res.get('tail_rate', float('nan')):.3f} "
                f"(theory {2**lam:.3f})"
            )
        return Claim(
            "sim-cooling-collapse",
            "VII, Figs. (scaling), (vt)",
            statement,
            None,
            "; ".join(rows),
            "agrees" if ok else "disagrees",
            "the nonlinear 1D velocity-bin integrator and the freely cooling linear cascade "
            "(cascade_theory/data/validation.json)",
            "The nonlinear 1D Boltzmann equation (the paper's Monte Carlo over velocity bins and "
            "a deterministic integrator on the same grid, lam = 1) and the linear tail process "
            "(lam = 1 and 1/2) all collapse onto the exact phi.",
        )

    return _statistical("sim-cooling-collapse", "VII", statement, build)


@_claim("angular-measure")
def _angular() -> Claim:
    rows, worst = [], mpmath.mpf(0)
    with mpmath.workdps(30):
        for d in (mpmath.mpf("1.5"), mpmath.mpf(2), mpmath.mpf(3), mpmath.mpf(7)):
            C = 1 / mpmath.beta(mpmath.mpf(1) / 2, (d - 1) / 2)  # Eq. (g)

            def weight_mu(x, d=d, C=C):  # mu = x^2 on [0, 1/2]: dmu mu^(-1/2) = 2 dx
                return 2 * C * (1 - x * x) ** ((d - 3) / 2)

            m = 2 / (d - 1)  # 1 - mu = t^m removes the endpoint singularity at mu = 1

            def weight_t(t, d=d, C=C, m=m):
                return C * m * (1 - t**m) ** (-mpmath.mpf(1) / 2)

            half = mpmath.mpf(1) / 2
            t_half = half ** (1 / m)
            x_half = mpmath.sqrt(half)
            total = mpmath.quad(weight_mu, [0, x_half]) + mpmath.quad(weight_t, [0, t_half])
            # <mu> on the sphere is 1/d (the mean squared cosine of a uniform direction)
            mean = mpmath.quad(lambda x, f=weight_mu: x * x * f(x), [0, x_half]) + mpmath.quad(
                lambda t, f=weight_t, m=m: (1 - t**m) * f(t), [0, t_half]
            )
            worst = max(worst, abs(total - 1), abs(mean - 1 / d))
            rows.append(
                f"d = {mpmath.nstr(d, 3)}: norm {mpmath.nstr(total, 15)}, <mu> = "
                f"{mpmath.nstr(mean, 12)}"
            )
    return Claim(
        "angular-measure",
        "IV B, Eq. (g)",
        "<g> = C int_0^1 g(mu) mu^(-1/2) (1 - mu)^((d-3)/2) dmu with C = 1/B(1/2, (d-1)/2) "
        "normalises the uniform impact direction.",
        None,
        "; ".join(rows),
        "agrees" if worst < 1e-25 else "disagrees",
        "mpmath quadrature at 30 digits; <mu> = 1/d for a uniform direction",
        "mu = cos^2(theta) of a uniform direction in d dimensions is Beta(1/2, (d-1)/2).",
    )


@_claim("homogeneity-index")
def _homogeneity() -> Claim:
    return Claim(
        "homogeneity-index",
        "II, Eq. (rate-1d)",
        "For a central potential U(r) ~ r^-nu the homogeneity index is lam = 1 - 2(d-1)/nu; "
        "lam = 1 hard spheres, lam = 0 Maxwell molecules.",
        None,
        "a definition quoted from the cited literature; the toolkit takes lam as a parameter",
        "unverifiable",
        "none (a cited result)",
        "Hard spheres are nu -> oo (lam = 1) and Maxwell molecules nu = 2(d-1) (lam = 0), "
        "consistent with the formula.",
    )
