"""The linear cascade with thermal targets: Eq. (lbe) with moving bulk particles.

The cascade of :mod:`cascade_theory.sim.cascade` lets a fast particle collide with
targets at rest, the limit ``v0/v -> 0`` in which Eq. (main) is exact.  Here the
targets move: a line of speed ``v`` meets a target ``u`` drawn from a given bulk
distribution (the driven gas's own measured speeds, or a Maxwellian), at the rate
of the gas kernel ``<|(v - u).n|^lam>_n``, and the collision is Eq. (rule) in full,

    v' = v - (1 - p) (g.n) n,   u' = u + (1 - p) (g.n) n,   g = v - u,   r = 1 - 2p,

both outgoing particles continuing as lines (as ``alpha v`` and ``beta v`` do in
Eq. (cp)).  Only the targets' motion is added: collisions between two fast
particles (the gas's nonlinearity) are left out.  Comparing the gas with this
cascade at the same ``v0`` and ``V`` therefore separates what the nonlinear gas
adds from what a finite range ``V/v0`` costs (issue 28).

Bulk and tail are split at a speed ``u_cut``: targets are the bulk below it
(its share of the distribution, renormalised), and a line stops when it falls
below ``u_cut``.  A stopped line has speed below ``u_cut`` and every target too, so
no particle it could produce exceeds ``2 u_cut``: the sink disturbs nothing above
``2 u_cut``, and a tail particle is never counted both as a line and as a target.

The estimator is the cascade's: one weighted line per source particle, at each
event the line follows child ``k`` with probability ``|v_k|^s0 / sum`` and its
weight is divided by that probability (so the expected weighted occupation is the
full branching process's), and each state adds ``weight / R(v)`` (its expected
dwell) to the speed histogram, with the total rate

    R(v) = <|g.n|^lam>_n averaged over targets = m E_u |v - u|^lam,
    m = <|n_1|^lam>_n = Gamma(d/2) Gamma((lam + 1)/2) / (sqrt(pi) Gamma((d + lam)/2)),

the target average by Gauss quadrature over the bulk histogram and the angle.
The next target is drawn from ``F(u) |v - u|^lam`` by rejection from the bulk with
acceptance ``(|v - u| / (v + u_cut))^lam`` (a bound that does not depend on ``u``);
the normal from the density ``|g_hat.n|^lam`` (``mu = (g_hat.n)^2`` is
Beta((lam + 1)/2, (d - 1)/2), Eq. (g)).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "Bulk",
    "collide",
    "maxwellian_bulk",
    "mean_rate",
    "thermal_cascade",
    "total_rate",
]


class Bulk:
    """A bulk speed distribution: probability per bin, uniform in ``v`` within a bin.

    Parameters
    ----------
    edges, weights : array_like
        Bin edges of the speeds and the (unnormalised) weight of each bin, e.g. a
        gas run's speed histogram.
    u_cut : float
        The bulk is the part below ``u_cut`` (bins above it dropped, the one across
        it cut at ``u_cut``), renormalised.

    Examples
    --------
    >>> b = Bulk([0.0, 1.0, 2.0, 3.0], [1, 1, 2], u_cut=2.5)
    >>> b.edges.tolist(), b.prob.tolist()
    ([0.0, 1.0, 2.0, 2.5], [0.333..., 0.333..., 0.333...])
    """

    def __init__(self, edges, weights, u_cut: float):
        from ..core.params import ParameterError

        edges = np.asarray(edges, dtype=float)
        weights = np.asarray(weights, dtype=float)
        if not u_cut > edges[0]:
            raise ParameterError("u_cut", u_cut, f"u_cut > {edges[0]:g} (the lowest edge)")
        keep = edges[:-1] < u_cut
        lo, hi, w = edges[:-1][keep], np.minimum(edges[1:][keep], u_cut), weights[keep]
        w = w * (hi - lo) / (edges[1:][keep] - lo)  # the part of the last bin below u_cut
        if not w.sum() > 0:
            raise ParameterError("weights", "zero below u_cut", "some weight below u_cut")
        self.edges = np.append(lo, hi[-1])
        self.prob = w / w.sum()
        self.u_cut = float(u_cut)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` speeds from the bulk."""
        k = rng.choice(len(self.prob), size=n, p=self.prob)
        return self.edges[k] + rng.random(n) * (self.edges[k + 1] - self.edges[k])

    def nodes(self, per_bin: int = 4) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Legendre speeds and weights (summing to 1) of the bulk distribution."""
        x, w = np.polynomial.legendre.leggauss(per_bin)
        lo, hi = self.edges[:-1, None], self.edges[1:, None]
        u = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x[None, :]
        return u.ravel(), (self.prob[:, None] * 0.5 * w[None, :]).ravel()


def maxwellian_bulk(d: int, v0: float, u_cut: float, bins: int = 400) -> Bulk:
    """The Maxwellian in ``d`` dimensions whose median speed is ``v0``, as a :class:`Bulk`.

    Examples
    --------
    >>> b = maxwellian_bulk(3, 1.0, 10.0)
    >>> u, w = b.nodes()
    >>> round(float(np.sum(w * (u <= 1.0))), 3)  # the median is v0
    0.5
    """
    from scipy.stats import chi

    scale = v0 / chi.median(d)  # speed / scale is chi with d degrees of freedom
    edges = np.linspace(0.0, u_cut, bins + 1)
    return Bulk(edges, np.diff(chi.cdf(edges / scale, d)), u_cut)


def mean_rate(d: int, lam: float) -> float:
    """``m = <|n_1|^lam>`` over the unit sphere in ``d`` dimensions.

    Examples
    --------
    >>> round(mean_rate(3, 1), 12), round(mean_rate(2, 1), 12)  # 1/2 and 2/pi
    (0.5, 0.636619772368)
    """
    if d == 1:
        return 1.0
    lg = math.lgamma
    return math.exp(lg(d / 2) + lg((lam + 1) / 2) - 0.5 * math.log(math.pi) - lg((d + lam) / 2))


def _angle_nodes(d: int, n: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Nodes ``c`` and weights (summing to 1) of the cosine between two random directions."""
    if d == 1:
        return np.array([-1.0, 1.0]), np.array([0.5, 0.5])
    from scipy.special import roots_jacobi

    a = (d - 3) / 2  # the cosine's density is proportional to (1 - c^2)^((d - 3)/2)
    c, w = roots_jacobi(n, a, a)
    return c, w / w.sum()


def total_rate(v, d: int, lam: float, bulk: Bulk) -> np.ndarray:
    """``R(v) = m E_u |v - u|^lam``: the collision rate of a line of speed ``v``.

    Examples
    --------
    One target speed ``u = 1/2`` in 3D hard spheres: ``E|v - u| = v + u^2/(3 v)`` for
    ``v > u`` (the average over the sphere), so ``R(2) = (2 + 1/24)/2``.

    >>> bulk = Bulk([0.4999999, 0.5000001], [1.0], u_cut=1.0)
    >>> round(float(total_rate(2.0, 3, 1.0, bulk)[0]), 6), round((2 + 1 / 24) / 2, 6)
    (1.020833, 1.020833)
    """
    v = np.atleast_1d(np.asarray(v, dtype=float))
    if lam == 0:
        return np.full(v.shape, 1.0)
    u, wu = bulk.nodes()
    c, wc = _angle_nodes(d)
    g2 = v[:, None, None] ** 2 + u[None, :, None] ** 2 - 2 * v[:, None, None] * u[None, :, None] * c
    mean = np.einsum("vuc,u,c->v", np.maximum(g2, 0.0) ** (lam / 2), wu, wc)
    return mean_rate(d, lam) * mean


def _random_unit(rng: np.random.Generator, n: int, d: int) -> np.ndarray:
    x = rng.standard_normal((n, d))
    return x / np.linalg.norm(x, axis=1, keepdims=True)


def collide(rng: np.random.Generator, v: np.ndarray, u: np.ndarray, lam: float, r: float):
    """Eq. (rule) for pairs ``(v, u)`` (rows), the normal drawn from ``|g_hat.n|^lam``.

    Returns ``(v', u')``: momentum ``v + u`` is conserved and the energy
    ``(1 - r^2)/4 (g.n)^2`` dissipated.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> v, u = rng.standard_normal((5, 3)), rng.standard_normal((5, 3))
    >>> v2, u2 = collide(rng, v, u, 1.0, 0.5)
    >>> bool(np.allclose(v2 + u2, v + u))
    True
    """
    n_pairs, d = v.shape
    p = (1 - r) / 2  # r = 1 - 2p, as in the paper
    g = v - u
    gn = np.linalg.norm(g, axis=1)
    ghat = g / np.where(gn > 0, gn, 1.0)[:, None]
    if d == 1:
        n = np.ones((n_pairs, 1))
    else:
        mu = rng.beta((lam + 1) / 2, (d - 1) / 2, n_pairs)  # Eq. (g): mu = (g_hat.n)^2
        e = _random_unit(rng, n_pairs, d)
        e -= np.sum(e * ghat, axis=1, keepdims=True) * ghat  # perpendicular to g
        e /= np.maximum(np.linalg.norm(e, axis=1, keepdims=True), 1e-300)
        n = np.sqrt(mu)[:, None] * ghat + np.sqrt(1 - mu)[:, None] * e
    kick = (1 - p) * np.sum(g * n, axis=1, keepdims=True) * n  # Eq. (rule)
    return v - kick, u + kick


def _draw_targets(rng, v: np.ndarray, d: int, lam: float, bulk: Bulk) -> np.ndarray:
    """Targets ``u`` (vectors) for lines of speeds ``v`` along e_1, from ``F(u) |v - u|^lam``."""
    out = np.empty((v.size, d))
    todo = np.arange(v.size)
    while todo.size:
        speed = bulk.sample(rng, todo.size)
        u = speed[:, None] * _random_unit(rng, todo.size, d)
        g = np.sqrt((v[todo] - u[:, 0]) ** 2 + np.sum(u[:, 1:] ** 2, axis=1))
        ok = rng.random(todo.size) < (g / (v[todo] + bulk.u_cut)) ** lam  # a bound free of u
        out[todo[ok]] = u[ok]
        todo = todo[~ok]
    return out


def _batch(rng, n, d, lam, r, V, bulk, edges, rate_grid, s0):
    counts = np.zeros(len(edges) - 1)
    log_grid, log_rate = rate_grid
    v = np.full(n, float(V))
    w = np.ones(n)
    events = 0
    for _ in range(1_000_000):
        if v.size == 0:
            return counts, events
        idx = np.searchsorted(edges, v, side="right") - 1
        inside = (idx >= 0) & (idx < len(counts))
        rate = np.exp(np.interp(np.log(v), log_grid, log_rate))
        np.add.at(counts, idx[inside], (w / rate)[inside])  # expected dwell 1/R(v)
        line = np.zeros((v.size, d))
        line[:, 0] = v  # isotropy: the line along e_1, the target's direction random
        a, b = collide(rng, line, _draw_targets(rng, v, d, lam, bulk), lam, r)
        sa, sb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
        ta, tb = sa**s0, sb**s0
        pa = ta / (ta + tb)
        take_a = rng.random(v.size) < pa
        v = np.where(take_a, sa, sb)
        w = w / np.where(take_a, pa, 1 - pa)
        events += v.size
        alive = v >= bulk.u_cut
        v, w = v[alive], w[alive]
    raise RuntimeError("thermal cascade lines did not reach the sink")  # pragma: no cover


def thermal_cascade(
    d: int,
    lam: float,
    r: float,
    V: float,
    bulk: Bulk,
    edges: np.ndarray,
    *,
    lines: int = 20000,
    batches: int = 20,
    seed: int = 0,
    s0: float = 1.5,
) -> dict:
    """Weighted lines from speed ``V`` down to ``bulk.u_cut``, colliding with ``bulk`` targets.

    Returns ``{"edges", "batch_counts" (batches x bins, dwell-weighted), "events"}``.
    States outside ``edges`` are not counted (a line can rise above ``V`` by up to a
    target's speed; below ``u_cut`` it has stopped).

    Examples
    --------
    Targets almost at rest reproduce Eq. (main): 2D hard spheres, r = 0, sigma = 4.149.

    >>> from cascade_theory.sim.convergence import local_exponent
    >>> from cascade_theory.sim.observe import log_edges
    >>> edges = log_edges(1e-4, 2.0, 10)
    >>> out = thermal_cascade(2, 1.0, 0.0, 1.0, maxwellian_bulk(2, 1e-6, 1e-5), edges,
    ...                       lines=4000, batches=8, seed=3)
    >>> s, sem = local_exponent(out["batch_counts"], edges, 2, (1e-3, 1e-1))
    >>> abs(s - 4.1492) < 4 * sem + 0.01
    True
    """
    from ..core.params import ParameterError

    edges = np.asarray(edges, dtype=float)
    if not V > bulk.u_cut:
        raise ParameterError("V", V, f"V > u_cut = {bulk.u_cut:g}")
    if not 0 <= lam <= 1:
        raise ParameterError("lam", lam, "0 <= lam <= 1")
    grid = np.geomspace(bulk.u_cut, 2 * (V + bulk.u_cut), 200)
    rate_grid = (np.log(grid), np.log(total_rate(grid, d, lam, bulk)))
    rng = np.random.default_rng(seed)
    per = max(1, lines // batches)
    runs = [_batch(rng, per, d, lam, r, V, bulk, edges, rate_grid, s0) for _ in range(batches)]
    return {
        "edges": edges,
        "batch_counts": np.array([c for c, _ in runs]),
        "events": int(sum(e for _, e in runs)),
    }
