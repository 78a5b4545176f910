"""The HCS engine (sim/hcs.py), the crossover (sim/crossover.py) and their claims.

Reference values: the exact a2 of inelastic Maxwell molecules re-derived here from
Eq. (rule) with sympy (moment equations close for lam = 0); Haff's law T ~ t^(-2/lam)
(Eq. (haff)); synthetic samples with a known exponential tail for the tail fit.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
import sympy as S  # noqa: N812

from cascade_theory.claims.sec8_outlook import HCS_EVIDENCE, crossover_claim, psi_claim
from cascade_theory.collision import PaperModel
from cascade_theory.sim.crossover import ks_distance, moment_scale
from cascade_theory.sim.crossover import run as run_crossover
from cascade_theory.sim.hcs import (
    C_EDGES,
    CoolingFrame,
    a2_first_sonine,
    a2_maxwell_exact,
    a2_of,
    a2_sonine_b,
    haff_fit,
    main,
    maxwellian_state,
    run,
    scaled_density,
    tail_fit,
)
from cascade_theory.sim.provenance import current_provenance
from cascade_theory.sim.scene import scene_from_dict


def _hcs(d, lam, r, particles=20000, duration=40.0, seed=1):
    return scene_from_dict(
        {
            "scene": {
                "engine": "hcs", "d": d, "lam": lam, "r": r, "particles": particles,
                "duration": duration, "warmup": 0.25, "batches": 10, "seed": seed,
            }
        }
    )  # fmt: skip


def _maxwell_a2_from_the_rule(d: int, r) -> S.Expr:
    """a2 of the Maxwell-molecule HCS from the moments of Eq. (rule), n uniform on the sphere.

    v1' = v1 - a (g.n) n, a = (1 + r)/2, g = v1 - v2; v1, v2 independent, isotropic.
    Averages over n: <n_i n_j> = delta/d, <n^4> terms = (3 sym delta delta)/(d(d+2)).
    """
    a, m2, m4 = S.Rational(1, 2) * (1 + S.nsimplify(r)), S.Symbol("M2"), S.Symbol("M4")
    dd = d * (d + 2)
    v1_gv1 = m4  # <v1^2 (g.v1)>
    v1sq_g2 = m4 + m2**2  # <v1^2 g^2>
    g2v1sq_2gv1sq = (m4 + m2**2) + 2 * (m4 + m2**2 / d)  # <g^2 v1^2 + 2 (g.v1)^2>
    g2_gv1 = m4 + m2**2 + 2 * m2**2 / d  # <g^2 (g.v1)>
    g4 = 2 * m4 + 2 * m2**2 + 4 * m2**2 / d  # <g^4>
    # Delta v1^4 = 2 v1^2 X + X^2, X = -2a (g.n)(v1.n) + a^2 (g.n)^2
    linear = 2 * (-2 * a * v1_gv1 / d + a**2 * v1sq_g2 / d)
    square = 4 * a**2 * g2v1sq_2gv1sq / dd - 12 * a**3 * g2_gv1 / dd + 3 * a**4 * g4 / dd
    dm4 = S.expand(linear + square)
    zeta = 2 * a * (1 - a) / d  # d M2/dt = -zeta M2
    A, B = S.diff(dm4, m4), S.diff(dm4, m2, 2) / 2
    ratio = -B / (A + 2 * zeta)  # stationary M4 / M2^2
    return S.nsimplify(S.simplify(ratio * S.Rational(d, d + 2) - 1))


@pytest.mark.parametrize(("d", "r"), [(2, "0.5"), (3, "0"), (3, "0.5"), (3, "0.9"), (5, "0.3")])
def test_maxwell_a2_closed_form_is_the_moment_equation_solution(d, r):
    derived = _maxwell_a2_from_the_rule(d, r)
    assert abs(float(derived) - a2_maxwell_exact(d, float(r))) < 1e-14


def test_sonine_formulas_at_known_points():
    # vNE at r = 0, d = 3: 16/81; method B: 16/97; both vanish at r = 1/sqrt(2) (1 - 2 r^2 = 0)
    assert a2_first_sonine(3, 0.0) == pytest.approx(16 / 81, rel=1e-15)
    assert a2_sonine_b(3, 0.0) == pytest.approx(16 / 97, rel=1e-15)
    assert abs(a2_first_sonine(2, 2**-0.5)) < 1e-15 and abs(a2_sonine_b(2, 2**-0.5)) < 1e-15
    # Garzo-Dufty 3D form: c*/2 = 16 (1 - r)(1 - 2 r^2) / (81 - 17 r + 30 r^2 (1 - r))
    r = 0.37
    assert a2_first_sonine(3, r) == pytest.approx(
        16 * (1 - r) * (1 - 2 * r * r) / (81 - 17 * r + 30 * r * r * (1 - r)), rel=1e-14
    )


def test_a2_of_a_maxwellian_and_of_a_shell():
    rng = np.random.default_rng(5)
    assert abs(a2_of(rng.normal(size=(400000, 3)))) < 0.01  # sd of the estimate ~ 0.003
    u = rng.normal(size=(1000, 2))
    u /= np.linalg.norm(u, axis=1)[:, None]  # |v| = 1: <v^4>/<v^2>^2 = 1, a2 = d/(d+2) - 1
    assert a2_of(u) == pytest.approx(2 / 4 - 1, abs=1e-12)


def test_dsmc_maxwell_a2_covers_the_exact_value_and_excludes_r_off_by_ten_percent():
    res = run(_hcs(3, 0.0, 0.5, particles=40000, duration=60.0))
    lo, hi = res["a2_ci"]
    assert lo <= a2_maxwell_exact(3, 0.5) <= hi
    wrong = a2_maxwell_exact(3, 0.55)  # r off by 10%: a2 = 0.164 instead of 0.207
    assert not lo <= wrong <= hi
    assert res["energy_ledger_error"] < 1e-12
    # lam = 0: T decays exponentially at the rate 2 a (1 - a)/d per unit time (a = 3/4)
    assert res["haff"]["zeta_ci"][0] <= 2 * 0.75 * 0.25 / 3 <= res["haff"]["zeta_ci"][1]


def test_haff_exponent_interval_covers_two_over_lam():
    res = run(_hcs(2, 1.0, 0.3))
    lo, hi = res["haff"]["m_ci"]
    assert lo <= 2.0 <= hi  # Eq. (haff): T ~ t^(-2/lam)
    assert not lo <= 2.2 <= hi


def _gaussian_shell_mass(a: float, b: float, d: int) -> float:
    """int_a^b of F(c) = pi^(-d/2) e^(-c^2) over the shell a < |c| < b (closed forms)."""
    if d == 2:  # 2 pi c e^(-c^2) / pi
        return math.exp(-a * a) - math.exp(-b * b)

    def cdf(c):  # d = 3: (4/sqrt(pi)) int c^2 e^(-c^2) dc
        return math.erf(c) - 2 / math.sqrt(math.pi) * c * math.exp(-c * c)

    return cdf(b) - cdf(a)


@pytest.mark.parametrize("d", [2, 3])
def test_scaled_frame_of_a_maxwellian_is_the_unit_gaussian(d):
    # c = |v| / v_T with v_T^2 = 2 <v^2> / d (the HCS scaling, docs/cooling.md): on any gas
    # <c^2> = d/2 exactly, and on a Maxwellian F(c) = pi^(-d/2) e^(-c^2) (int F d^d c = 1).
    # With v_T^2 = <v^2>/d instead, <c^2> = d and the histogram misses the Gaussian's shell
    # masses by tens of standard errors.
    frame = CoolingFrame(maxwellian_state(PaperModel(d, 1.0, 0.0), 40000, 11))
    c = frame.scaled()
    assert np.mean(c**2) == pytest.approx(d / 2, rel=1e-12)
    counts = np.histogram(c, C_EDGES)[0]
    x, F = scaled_density(counts, d)
    mass = np.array([_gaussian_shell_mass(a, b, d) for a, b in itertools.pairwise(C_EDGES)])
    expected = mass * c.size
    keep = expected > 200
    assert np.count_nonzero(keep) >= 8
    z = (counts[keep] - expected[keep]) / np.sqrt(expected[keep])  # Poisson standard errors
    assert np.max(np.abs(z)) < 4.5, z  # 4.5 sigma over about 20 bins: a false alarm ~ 1e-4
    # F is the density per unit d-volume: at the bin nearest c = 1/2 it is the Gaussian's
    # (bin-averaged over the shell, within the bin's Poisson error)
    k = int(np.argmin(np.abs(x - 0.5)))
    shell = 2 * math.pi ** (d / 2) / math.gamma(d / 2) * (C_EDGES[k + 1] ** d - C_EDGES[k] ** d) / d
    assert F[k] == pytest.approx(mass[k] / shell, rel=5 / math.sqrt(expected[k]))


def test_haff_law_for_lam_one_half_is_a_straight_line_in_t():
    # Eq. (haff) for lam = 1/2: T^(-1/4) grows linearly in physical time (T ~ t^-4)
    frame = CoolingFrame(maxwellian_state(PaperModel(3, 0.5, 0.3), 10000, 2))
    for _ in range(60):
        frame.step(1.0)
    tau, t, lnT = np.array(frame.log_t_series).T
    sel = tau >= 20

    def bend(m):  # relative residual of a straight line through T^(-1/m) against t
        y = np.exp(-lnT[sel] / m)
        return np.max(np.abs(y - np.polyval(np.polyfit(t[sel], y, 1), t[sel]))) / np.ptp(y)

    ms = np.linspace(3.0, 5.0, 401)
    best = ms[np.argmin([bend(m) for m in ms])]
    assert abs(best - 4.0) < 0.1 and bend(4.0) < 0.01  # 4.4 (10% off) is excluded
    # the block estimate of m covers 2/lam = 4 (with the chunk's zeta frozen it read 4.01-4.06)
    lo, hi = haff_fit(frame.log_t_series, 0.5, 20.0, 5)["m_ci"]
    assert lo <= 4.0 <= hi and hi - lo < 0.1


def test_momentum_residue_does_not_freeze_the_gas():
    # Regression: without removing the round-off momentum at each rescaling, a 2D r = 0 gas
    # collapsed onto one drifting velocity (a2 -> -0.5) after about 30 decades of cooling.
    frame = CoolingFrame(maxwellian_state(PaperModel(2, 1.0, 0.0), 10000, 3))
    for _ in range(130):
        frame.step(1.0)
    assert frame.log_temp / math.log(10) < -35
    assert a2_of(frame.state.u) > 0.1  # the HCS: 0.22 (docs/cooling.md)


def test_physical_time_follows_haff_in_the_scaled_frame():
    frame = CoolingFrame(maxwellian_state(PaperModel(2, 1.0, 0.5), 10000, 4))
    for _ in range(40):
        frame.step(1.0)
    fit = haff_fit(frame.log_t_series, 1.0, 10.0, 5)
    # lam = 1: T^(-1/2) is linear in physical t (Eq. (haff)); residual of a line over 30 tau0
    tau, t, lnT = np.array(frame.log_t_series).T
    sel = tau >= 10
    y = np.exp(-lnT[sel] / 2)
    resid = y - np.polyval(np.polyfit(t[sel], y, 1), t[sel])
    assert np.max(np.abs(resid)) / np.ptp(y) < 0.01
    assert fit["m_ci"][0] <= 2 <= fit["m_ci"][1]


@pytest.mark.machine
@pytest.mark.parametrize("lam", [1.0, 0.5])
def test_haff_fit_on_a_chunked_series(lam):
    # What CoolingFrame records: chunks of frame time 1, each starting at the frame
    # temperature, so physical time advances by dtau T_start^(-lam/2) per chunk while the
    # gas follows Haff's law dT/dt = -zeta T^(1 + lam/2) (Eq. (haff)) exactly, zeta = 1.
    zeta, rows, T, t = 1.0, [], 1.0, 0.0
    for k in range(60):
        rows.append((float(k), t, math.log(T)))
        t_next = t + T ** (-lam / 2)  # the chunk's physical length
        T = (1 + lam * zeta / 2 * t_next) ** (-2 / lam)  # T0 = 1 at t = 0
        t = t_next
    fit = haff_fit(rows, lam, 5.0, 5)
    # closed forms: zeta = 1, t0 = 2 / (lam zeta T_a^(lam/2)), m = 2 / lam in every block
    T_a = math.exp(rows[5][2])  # the first row of the fit
    assert fit["zeta"] == pytest.approx(zeta, rel=1e-9)
    assert fit["t0"] == pytest.approx(2 / (lam * zeta * T_a ** (lam / 2)), rel=1e-9)
    assert fit["m_ci"][1] - fit["m_ci"][0] < 1e-6 and fit["m"] == pytest.approx(2 / lam, rel=1e-6)
    # the plain quotient ln(T0/T1)/dtau read the chunk's drop as zeta dtau: it is 19% (lam = 1)
    # and 10% (lam = 1/2) low here, and the early blocks' m was biased high with it
    plain = -(rows[6][2] - rows[5][2])
    assert abs(plain / zeta - 1) > 0.09


def _exponential_tail_counts(d, A, b, blocks=10, n=200000, seed=9):
    """Counts of c for the speed density c^(d-1) exp(-A c^b), by inverse transform of a grid."""
    rng = np.random.default_rng(seed)
    grid = np.linspace(0, 20, 400001)
    dens = grid ** (d - 1) * np.exp(-A * grid**b)
    cdf = np.cumsum(dens)
    cdf /= cdf[-1]
    return np.array(
        [np.histogram(np.interp(rng.random(n), cdf, grid), C_EDGES)[0] for _ in range(blocks)]
    )


@pytest.mark.slow
@pytest.mark.machine
def test_tail_fit_recovers_an_exponential_and_excludes_b_off_by_ten_percent():
    fit = tail_fit(_exponential_tail_counts(2, 3.0, 1.0, n=1000000), 2, 1.0)
    window = fit["windows"][0]
    lo, hi = window["b_ci"]
    assert lo <= 1.0 <= hi and not lo <= 1.1 <= hi
    assert fit["decades"] > 4


def test_moment_scale_and_ks_distance():
    u = np.zeros((4, 2))
    u[:, 0] = [1.0, 1.0, 1.0, 2.0]  # V_8 = (3 + 2^9) / (3 + 2^8)
    assert moment_scale(u) == pytest.approx(515 / 259, rel=1e-14)
    a = np.histogram(np.random.default_rng(1).random(10000), np.linspace(0, 1, 11))[0]
    assert ks_distance(a, a) == 0.0


@pytest.mark.slow
def test_crossover_leaves_the_cutoff_form_then_joins_the_hcs():
    scene = scene_from_dict(
        {
            "scene": {"engine": "crossover", "d": 2, "particles": 20000, "duration": 230.0},
            "effects": {"injection": {"kind": "lottery", "rate": 1e-3}, "switch_off": {"at": 200}},
        }
    )
    res = run_crossover(scene)
    first, thr = res["crossover"][0], res["reference"]["ks_threshold"]
    assert first["rho"] > 3 and first["ks"] > 10 * thr  # a power-law state, far from the HCS
    assert res["t_leave"] is not None and res["t_join"] is not None
    assert res["t_leave"] <= res["t_join"] < 30
    assert res["final"]["ks"] < thr and abs(res["final"]["rho"] - 1) < 0.3


def test_interrupt_gives_a_partial_result():
    def stop(k, total):
        if k == 5:
            raise KeyboardInterrupt

    res = run(_hcs(2, 1.0, 0.5, particles=2000, duration=40.0), stop)
    assert res["partial"] and res["t_reached"] == 5.0 and "a2" not in res


def test_regeneration_entry_point_refuses_other_arguments(capsys):
    assert main(["--bogus"]) == 2
    assert "usage" in capsys.readouterr().err


# ------------------------------------------------------------------ claims ----
def _evidence(tmp_path, change=None):
    data = json.loads(HCS_EVIDENCE.read_text(encoding="utf-8"))
    if change:
        change(data)
    path = tmp_path / "hcs.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def _current(data):
    data["_provenance"] = current_provenance(list(data["_provenance"]["scene_hashes"]))


def test_claims_without_evidence_are_unverifiable(tmp_path):
    assert psi_claim(tmp_path / "absent.json").status == "unverifiable"
    assert crossover_claim(tmp_path / "absent.json").status == "unverifiable"


def test_claims_on_current_evidence_agree(tmp_path):
    path = _evidence(tmp_path, _current)
    assert psi_claim(path).status == "agrees"
    assert crossover_claim(path).status == "agrees"


def test_stale_evidence_caps_at_qualified(tmp_path):
    def stale(data):
        data["_provenance"]["code_hash"] = "0" * 64

    path = _evidence(tmp_path, stale)
    assert psi_claim(path).status == "qualified"
    assert "stale" in crossover_claim(path).explanation


def test_a_gaussian_tail_disagrees_with_eq_psi(tmp_path):
    def gaussian(data):
        _current(data)
        for name in ("hcs-2d-hard-spheres", "hcs-3d-hard-spheres"):
            for w in data["scenes"][name]["tail"]["windows"]:
                w["b"], w["b_ci"] = 2.0, [1.95, 2.05]

    assert psi_claim(_evidence(tmp_path, gaussian)).status == "disagrees"


def test_a_crossover_that_never_joins_disagrees(tmp_path):
    def never(data):
        _current(data)
        res = data["scenes"]["crossover-2d-hard-spheres"]
        res["t_join"] = None
        res["final"]["ks"] = 0.2

    assert crossover_claim(_evidence(tmp_path, never)).status == "disagrees"


def test_figures_exist_for_the_docs():
    folder = HCS_EVIDENCE.parent.parent.parent / "docs" / "figures"
    for name in ("hcs-tails.png", "hcs-a2.png", "hcs-crossover.png"):
        assert (folder / name).stat().st_size > 1000, name
