"""The thermal-target cascade (sim/thermal.py): its collision, its rates and its limit.

Every expected value comes from the physics, not from the code: momentum and the
energy loss of Eq. (rule), the Beta law of mu of Eq. (g), closed forms of the mean
relative speed, and Eq. (main) (``cascade_theory.sigma``) for targets at rest.
"""

import math

import numpy as np
import pytest
from scipy import integrate, special

import cascade_theory as ct
from cascade_theory.core.params import ParameterError
from cascade_theory.sim.convergence import local_exponent
from cascade_theory.sim.observe import log_edges
from cascade_theory.sim.thermal import (
    Bulk,
    _draw_targets,
    collide,
    maxwellian_bulk,
    mean_rate,
    thermal_cascade,
    total_rate,
)


@pytest.mark.parametrize("d", [1, 2, 3])
@pytest.mark.parametrize("r", [0.0, 0.5, 0.9])
def test_collision_conserves_momentum_and_dissipates_the_rule_energy(d, r):
    rng = np.random.default_rng(d + int(10 * r))
    v, u = rng.standard_normal((500, d)) * 3, rng.standard_normal((500, d))
    v2, u2 = collide(rng, v, u, 1.0, r)
    assert np.allclose(v2 + u2, v + u, atol=1e-12)  # momentum, Eq. (rule)
    p = (1 - r) / 2  # the paper's r = 1 - 2p
    kick = v - v2  # = (1 - p) (g.n) n
    gn2 = np.sum(kick**2, axis=1) / (1 - p) ** 2  # (g.n)^2
    loss = 0.5 * (np.sum(v**2 + u**2, axis=1) - np.sum(v2**2 + u2**2, axis=1))
    assert np.allclose(loss, (1 - r**2) / 4 * gn2, rtol=1e-9, atol=1e-12)  # energy, Eq. (rule)


@pytest.mark.parametrize(("d", "lam"), [(2, 1.0), (3, 1.0), (3, 0.0), (2, 0.5)])
def test_normal_follows_the_rate_weighted_angle_law(d, lam):
    # mu = (g_hat.n)^2 is Beta((lam+1)/2, (d-1)/2) (Eq. (g)): mean (lam+1)/(lam+d)
    rng = np.random.default_rng(5)
    n = 40000
    v, u = rng.standard_normal((n, d)), np.zeros((n, d))
    v2, _ = collide(rng, v, u, lam, 0.0)
    mu = np.sum((v - v2) ** 2, axis=1) / (0.5**2 * np.sum(v**2, axis=1))  # r = 0: 1 - p = 1/2
    a, b = (lam + 1) / 2, (d - 1) / 2
    mean, sd = a / (a + b), math.sqrt(a * b / ((a + b) ** 2 * (a + b + 1)))
    assert abs(mu.mean() - mean) < 4 * sd / math.sqrt(n)


def test_mean_rate_against_quadrature():
    # <|n_1|^lam> over the sphere: the cosine's density ~ (1 - c^2)^((d-3)/2)
    for d, lam in [(2, 1.0), (3, 1.0), (3, 0.5), (4, 0.3)]:
        w = lambda c, d=d: (1 - c * c) ** ((d - 3) / 2)  # noqa: E731
        num = integrate.quad(lambda c, lam=lam, w=w: abs(c) ** lam * w(c), -1, 1)[0]
        assert abs(mean_rate(d, lam) - num / integrate.quad(w, -1, 1)[0]) < 1e-8


def _one_speed(u):
    return Bulk([u * (1 - 1e-9), u * (1 + 1e-9)], [1.0], u_cut=2 * u)


def test_total_rate_against_closed_forms():
    v, u = 2.0, 0.5
    # 3D hard spheres: <|v - u|> over directions = v + u^2/(3v) for u < v; m = 1/2
    assert abs(total_rate(v, 3, 1.0, _one_speed(u))[0] - 0.5 * (v + u * u / (3 * v))) < 1e-7
    # 2D hard spheres: <|v - u|> = (2/pi)(v + u) E(k^2), k = 2 sqrt(vu)/(v + u); m = 2/pi
    k2 = 4 * v * u / (v + u) ** 2
    exact = 2 / math.pi * (2 / math.pi) * (v + u) * special.ellipe(k2)
    assert abs(total_rate(v, 2, 1.0, _one_speed(u))[0] - exact) < 1e-7
    # lam = 1/2 in 3D: an independent quadrature over the cosine
    num = integrate.quad(lambda c: (v * v + u * u - 2 * v * u * c) ** 0.25, -1, 1)[0] / 2
    assert abs(total_rate(v, 3, 0.5, _one_speed(u))[0] - mean_rate(3, 0.5) * num) < 1e-7
    assert total_rate([1.0, 5.0], 3, 0.0, _one_speed(u)).tolist() == [1.0, 1.0]  # Maxwell


def test_targets_are_drawn_with_the_rate_weight():
    # accepted targets have density F(u)|v - u|^lam / E_F|v - u|^lam, so the mean of
    # |v - u|^-lam over them is 1 / E_F|v - u|^lam = m / R(v)
    rng = np.random.default_rng(2)
    bulk = maxwellian_bulk(3, 1.0, 4.0)
    v = np.full(60000, 1.5)
    u = _draw_targets(rng, v, 3, 1.0, bulk)
    g = np.linalg.norm(u - np.array([1.5, 0.0, 0.0]), axis=1)
    want = mean_rate(3, 1.0) / total_rate(1.5, 3, 1.0, bulk)[0]
    x = 1 / g
    assert abs(x.mean() - want) < 4 * x.std() / math.sqrt(x.size)


@pytest.mark.parametrize(("d", "lam", "r"), [(3, 1.0, 0.8), (2, 0.0, 0.8)])
def test_targets_at_rest_give_eq_main(d, lam, r):
    """Power: within 4 errors of Eq. (main) at r, and r 10% higher is excluded."""
    edges = log_edges(1e-5, 2.0, 10)
    out = thermal_cascade(
        d, lam, r, 1.0, maxwellian_bulk(d, 1e-7, 1e-6), edges, lines=8000, batches=8, seed=11
    )
    s, sem = local_exponent(out["batch_counts"], edges, d, (1e-3, 1e-1))
    theory = float(ct.sigma(d, lam, str(r), digits=15))
    wrong = float(ct.sigma(d, lam, str(round(1.1 * r, 6)), digits=15))
    assert abs(s - theory) < 4 * sem + 2e-3  # 2e-3: the binned window's bias
    assert abs(wrong - theory) > 8 * sem


def test_bad_input_names_the_parameter():
    with pytest.raises(ParameterError, match="u_cut"):
        Bulk([1.0, 2.0], [1.0], u_cut=0.5)
    with pytest.raises(ParameterError, match="weights"):
        Bulk([1.0, 2.0, 3.0], [0.0, 1.0], u_cut=1.5)
    with pytest.raises(ParameterError, match=r"V = 0\.5"):
        thermal_cascade(2, 1.0, 0.0, 0.5, maxwellian_bulk(2, 1.0, 1.0), log_edges(0.1, 10))
    with pytest.raises(ParameterError, match="lam"):
        thermal_cascade(2, 1.5, 0.0, 5.0, maxwellian_bulk(2, 1.0, 1.0), log_edges(0.1, 10))
