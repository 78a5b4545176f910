"""An independent DSMC of the homogeneous cooling state (test helper, not in the package).

It shares no code with ``cascade_theory/sim/gas.py`` or ``sim/hcs.py``: plain numpy,
the spatially homogeneous Boltzmann equation for inelastic hard spheres/disks
(collision kernel ``|g.n|``, Eq. (be-a) with ``lam = 1``) as Bird's no-time-counter
scheme with small batches of disjoint candidate pairs:

- each step draws ``K = share N / 2`` candidate pairs uniformly (with replacement);
  pairs that share a particle with another candidate of the batch are dropped (this
  depends on the indices only, never on the velocities, so the survivors are still
  uniform pairs and disjoint, and can be applied at once);
- each pair draws ``n`` uniform on the unit sphere (normalised Gaussian) and collides
  with probability ``|g.n| / bound`` (``g = v_i - v_j``, velocities in units of
  ``v_T``), with Eq. (rule) ``v_i -= a (g.n) n``, ``v_j += a (g.n) n``, ``a = (1 + r)/2``;
  pairs with ``|g.n| > bound`` (counted in ``clipped``) would be under-weighted;
- every 0.1 collisions per particle the total momentum (zero up to round-off) is
  removed, the velocities are rescaled to ``v_T^2 = 2 <v^2> / d = 1`` (the scaled
  frame of the HCS: a global rescaling changes every rate by the same factor, i.e.
  only the clock, which counts collisions) and ``a2 = d <v^4>/((d + 2) <v^2>^2) - 1``
  is sampled.

Step error: within a batch a particle collides at most once, so the scheme differs
from the exact Kac process by ``O(q)``, ``q`` the probability that a given particle
collides in one step (about ``share <|g.n|>/bound``).  The first version paired all
particles every step (``share = 1``, collision probability ``h |g.n|``); its a2 at
r = 0.8 moved by 6-8% between ``h = 0.1`` and ``0.05`` (docs/cooling.md section 6), hence
the small batches: ``q`` is 20 times smaller here (share 0.04, bound 8) at a similar cost
per collision.  Intervals are batch means over ``blocks`` consecutive blocks of samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

__all__ = ["ReferenceA2", "run_reference"]


@dataclass(frozen=True)
class ReferenceA2:
    """a2 of the independent DSMC with its 95% batch-means interval."""

    d: int
    r: float
    particles: int
    share: float
    a2: float
    ci: tuple[float, float]
    collisions_per_particle: float
    clipped: int


def _a2(v: np.ndarray) -> float:
    s = np.einsum("ij,ij->i", v, v)
    d = v.shape[1]
    return float(d * np.mean(s * s) / ((d + 2) * np.mean(s) ** 2) - 1)


def _rescale(v: np.ndarray) -> None:
    v -= v.mean(axis=0)
    v *= math.sqrt(0.5 * v.shape[1] / np.mean(np.einsum("ij,ij->i", v, v)))


def _step(v: np.ndarray, a: float, pairs: int, bound: float, rng) -> tuple[int, int]:
    """One batch of candidate pairs; returns (accepted collisions, pairs with |g.n| > bound)."""
    n, d = v.shape
    idx = rng.integers(0, n, size=2 * pairs)
    order = np.argsort(idx)
    twice = idx[order[1:]] == idx[order[:-1]]  # an index drawn twice (i == j included)
    clash = np.zeros(2 * pairs, dtype=bool)
    clash[order[1:][twice]] = True
    clash[order[:-1][twice]] = True
    ok = ~(clash[:pairs] | clash[pairs:])
    i, j = idx[:pairs][ok], idx[pairs:][ok]
    e = rng.normal(size=(i.size, d))
    e /= np.sqrt(np.einsum("ij,ij->i", e, e))[:, None]  # n uniform on the sphere
    gn = np.einsum("ij,ij->i", v[i] - v[j], e)
    hit = rng.random(i.size) * bound < np.abs(gn)  # the kernel |g.n| (lam = 1)
    dv = (a * gn[hit])[:, None] * e[hit]  # Eq. (rule)
    v[i[hit]] -= dv
    v[j[hit]] += dv
    return int(np.count_nonzero(hit)), int(np.count_nonzero(np.abs(gn) > bound))


def _interval(x: np.ndarray, blocks: int) -> tuple[float, tuple[float, float]]:
    means = np.array([b.mean() for b in np.array_split(x, blocks)])
    half = float(stats.t.ppf(0.975, blocks - 1) * means.std(ddof=1) / math.sqrt(blocks))
    m = float(means.mean())
    return m, (m - half, m + half)


def run_reference(
    d: int,
    r: float,
    particles: int = 50000,
    share: float = 0.04,
    collisions: float = 200.0,
    warmup: float = 20.0,
    blocks: int = 10,
    seed: int = 1,
    bound: float = 8.0,
) -> ReferenceA2:
    """a2 of the hard-sphere HCS by the independent DSMC.

    Parameters
    ----------
    d, r : dimension (2 or 3) and restitution coefficient.
    particles : N.
    share : candidates per step as a share of the particles (``K = share N / 2``
        pairs): the step; halve it to check convergence.
    collisions, warmup : collisions per particle measured, and before the measurement.
    blocks : batch-means blocks of the 95% t-interval.
    seed : seed of the numpy generator.
    bound : acceptance bound of ``|g.n|`` in units of ``v_T``.

    Examples
    --------
    >>> res = run_reference(3, 0.0, particles=4000, collisions=10.0, warmup=5.0, blocks=5)
    >>> bool(0.08 < res.a2 < 0.26), res.clipped  # HCS a2 ~ 0.16 at r = 0 (3D)
    (True, 0)
    """
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(particles, d))
    _rescale(v)
    a = 0.5 * (1 + r)
    pairs = max(int(share * particles / 2), 1)
    done, clipped, samples, next_sample = 0, 0, [], 0.05 * particles
    while done < (warmup + collisions) * particles / 2:
        hits, clip = _step(v, a, pairs, bound, rng)
        done += hits
        clipped += clip
        if done >= next_sample:  # every 0.1 collisions per particle
            next_sample += 0.05 * particles
            _rescale(v)
            if done >= warmup * particles / 2:
                samples.append(_a2(v))
    m, ci = _interval(np.asarray(samples), blocks)
    return ReferenceA2(d, r, particles, share, m, ci, 2 * done / particles - warmup, clipped)


if __name__ == "__main__":  # python tests/sim/hcs_reference_dsmc.py d r N share collisions seed
    import sys

    args = sys.argv[1:]
    d, r, n, share, coll, seed = args
    res = run_reference(int(d), float(r), int(n), float(share), float(coll), seed=int(seed))
    print(res)
