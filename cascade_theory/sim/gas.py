"""Nonlinear DSMC of the driven granular gas (Sec. VI), compiled with numba.

The Kac-type master process of the Boltzmann equation: every pair (i, j)
collides at rate ``(1/N) <|(u_i - u_j).n|^lam>_n`` with ``n`` uniform on the
sphere, and a collision applies Eq. (rule) to both particles (momentum
conserved to round-off, energy ``p(1-p) ((u_i - u_j).n)^2`` dissipated).

Majorant
--------
Plain acceptance-rejection bounds every pair by the largest relative speed,
and once the tail reaches ``V >> v0`` almost every trial is rejected.  Here
the bound is per pair: for ``0 < lam <= 1``,
``|g.n|^lam <= |g|^lam <= (|u_i| + |u_j|)^lam <= |u_i|^lam + |u_j|^lam``
(subadditivity of ``x^lam``).  Proposing ``i`` with probability proportional
to ``m_i = |u_i|^lam`` (a Fenwick tree, ``O(log N)`` per draw and update) and
``j`` uniformly gives pairs with probability proportional to ``m_i + m_j``;
accepting with ``|g.n|^lam/(m_i + m_j)`` is exact.  The acceptance stays near
``<|cos|^lam>`` when one particle is fast, whatever its speed.  For Maxwell
molecules (``lam = 0``) every uniform pair is accepted.

Injection (only if the scene asks), at rate ``gamma`` per particle:
``lottery`` (the energy-loss counter is awarded, the paper's protocol) or
``maxwellian`` (an energy ``T chi^2_d / 2``).  The paper gives the award to one
random particle; here it goes to a random *pair*, kicked apart along a random
direction, so that momentum stays exactly conserved.  (Rescaling one particle's
speed injects momentum along its velocity; the drift then takes up the energy
and the gas condenses onto one common velocity, with no relative motion left to
dissipate: a run of the one-particle protocol froze this way after about 1000
mean free times.)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .fenwick import _fenwick_add, _fenwick_build, _fenwick_find, tree_total

__all__ = ["GasState", "plain_rejection_rate", "run_gas_until"]


@njit(cache=True)
def _seed(seed):
    np.random.seed(seed)


@njit(cache=True)
def _unit_vector(d, out):
    if d == 1:
        out[0] = 1.0 if np.random.random() < 0.5 else -1.0
        return
    if d == 2:
        angle = 2.0 * math.pi * np.random.random()
        out[0] = math.cos(angle)
        out[1] = math.sin(angle)
        return
    if d == 3:  # Archimedes: z uniform on [-1, 1]
        z = 2.0 * np.random.random() - 1.0
        angle = 2.0 * math.pi * np.random.random()
        rho = math.sqrt(1.0 - z * z)
        out[0] = rho * math.cos(angle)
        out[1] = rho * math.sin(angle)
        out[2] = z
        return
    norm = 0.0
    for k in range(d):
        out[k] = np.random.normal()
        norm += out[k] * out[k]
    norm = math.sqrt(norm)
    for k in range(d):
        out[k] /= norm


@njit(cache=True)
def _partner(n, i):
    """A particle index uniform among the n - 1 others than i."""
    j = np.random.randint(n - 1)
    return j + 1 if j >= i else j


@njit(cache=True)
def _normal_relative(u, i, j, nvec):
    """(u_i - u_j).n for a fresh uniform unit vector n (stored in nvec)."""
    _unit_vector(u.shape[1], nvec)
    gn = 0.0
    for c in range(u.shape[1]):
        gn += (u[i, c] - u[j, c]) * nvec[c]
    return gn


@njit(cache=True)
def _speed_pow(u, i, lam):
    s = 0.0
    for k in range(u.shape[1]):
        s += u[i, k] * u[i, k]
    if lam == 1.0:
        return math.sqrt(s)
    return s ** (lam / 2)


@njit(cache=True)
def _kick(u, i, j, energy, nvec):
    """Add kinetic energy ``energy`` to the pair (i, j), conserving momentum exactly.

    Particle i gets ``+delta e`` and j gets ``-delta e`` along a random unit vector
    e; ``delta^2 + delta (u_i - u_j).e = energy`` fixes ``delta >= 0``.
    """
    d = u.shape[1]
    _unit_vector(d, nvec)
    c = 0.0
    for k in range(d):
        c += (u[i, k] - u[j, k]) * nvec[k]
    delta = 0.5 * (-c + math.sqrt(c * c + 4.0 * energy))
    for k in range(d):
        u[i, k] += delta * nvec[k]
        u[j, k] -= delta * nvec[k]


@njit(cache=True)
def _run(u, m, tree, lam, p, t, t_stop, inj_kind, gamma, temperature, inj_until, acc):
    """Advance to t_stop.

    acc: [dissipated, injected, loss_counter, collisions, candidates, injections,
    awarded_energy_sum].
    """
    n, d = u.shape
    nvec = np.zeros(d)
    q1 = 1.0 - p
    updates = 0
    total = tree_total(tree) if lam != 0.0 else 0.0  # running sum of m, rebuilt with the tree
    while True:
        if lam == 0.0:
            coll_rate = (n - 1) / 2.0
        else:
            coll_rate = (n - 1) / n * total
        inj_rate = n * gamma if (inj_kind > 0 and t < inj_until) else 0.0
        rate = coll_rate + inj_rate
        dt = -math.log(1.0 - np.random.random()) / rate
        if t + dt >= t_stop:
            return t_stop
        t += dt
        if inj_rate > 0.0 and np.random.random() * rate < inj_rate:
            k = np.random.randint(n)
            kk = _partner(n, k)
            if inj_kind == 1:  # lottery: award the loss counter
                energy = acc[2]
                acc[2] = 0.0
            else:  # maxwellian: T chi^2_d / 2
                energy = 0.0
                for _ in range(d):
                    z = np.random.normal()
                    energy += 0.5 * temperature * z * z
            _kick(u, k, kk, energy, nvec)
            acc[1] += energy
            acc[5] += 1
            acc[6] += energy
            if lam != 0.0:
                for idx in (k, kk):
                    new = _speed_pow(u, idx, lam)
                    _fenwick_add(tree, idx, new - m[idx])
                    total += new - m[idx]
                    m[idx] = new
            continue
        acc[4] += 1
        if lam == 0.0:
            i = np.random.randint(n)
        else:
            i = _fenwick_find(tree, np.random.random() * total)
        j = _partner(n, i)
        gn = _normal_relative(u, i, j, nvec)
        if lam != 0.0:
            bound = m[i] + m[j]
            rate_ij = abs(gn) if lam == 1.0 else abs(gn) ** lam
            if bound <= 0.0 or np.random.random() * bound >= rate_ij:
                continue
        for c in range(d):  # Eq. (rule)
            delta = q1 * gn * nvec[c]
            u[i, c] -= delta
            u[j, c] += delta
        loss = p * q1 * gn * gn
        acc[0] += loss
        acc[2] += loss
        acc[3] += 1
        if lam != 0.0:
            mi = _speed_pow(u, i, lam)
            mj = _speed_pow(u, j, lam)
            _fenwick_add(tree, i, mi - m[i])
            _fenwick_add(tree, j, mj - m[j])
            total += (mi - m[i]) + (mj - m[j])
            m[i] = mi
            m[j] = mj
            updates += 1
            if updates >= 4 * n:  # rebuild: no drift of the float sums
                tree[:] = _fenwick_build(m)
                total = tree_total(tree)
                updates = 0


@njit(cache=True)
def _plain(u, lam, p, n_trials, bound):
    """Plain acceptance-rejection with one global bound: accepted collisions in n_trials."""
    n, d = u.shape
    nvec = np.zeros(d)
    q1 = 1.0 - p
    accepted = 0
    for _ in range(n_trials):
        i = np.random.randint(n)
        j = _partner(n, i)
        gn = _normal_relative(u, i, j, nvec)
        if np.random.random() * bound >= abs(gn) ** lam:
            continue
        for c in range(d):
            delta = q1 * gn * nvec[c]
            u[i, c] -= delta
            u[j, c] += delta
        accepted += 1
    return accepted


class GasState:
    """Particles, majorant tree and the energy ledger of one DSMC run."""

    def __init__(self, n: int, d: int, lam: float, r: float, seed: int):
        _seed(seed)
        rng = np.random.default_rng(seed)
        u = rng.uniform(-1.0, 1.0, size=(n, d))  # Sec. VI: uniform on [-1, 1]
        u -= u.mean(axis=0)
        self.u = np.ascontiguousarray(u)
        self.d, self.lam, self.p = d, float(lam), (1 - r) / 2
        self.m = np.array([_speed_pow(self.u, i, self.lam) for i in range(n)])
        self.tree = _fenwick_build(self.m)
        self.t = 0.0
        self.acc = np.zeros(7)
        self.initial_energy = self.kinetic_energy()
        self.initial_momentum = self.u.sum(axis=0)
        self.tau0 = 1.0 / self.collision_frequency(rng)

    def kinetic_energy(self) -> float:
        """Total kinetic energy ``(1/2) sum |u|^2``."""
        return 0.5 * float(np.sum(self.u * self.u))

    def collision_frequency(self, rng) -> float:
        """Mean collisions per particle per unit time (2 x pair events / N), estimated."""
        n, d, lam = len(self.u), self.d, self.lam
        k = min(200000, n * (n - 1) // 2)
        i = rng.integers(0, n, k)
        j = (i + rng.integers(1, n, k)) % n
        g = np.linalg.norm(self.u[i] - self.u[j], axis=1)
        c_lam = math.exp(
            math.lgamma(d / 2)
            + math.lgamma((lam + 1) / 2)
            - 0.5 * math.log(math.pi)
            - math.lgamma((d + lam) / 2)
        )  # <|n_1|^lam> on the unit sphere
        return (n - 1) / n * c_lam * float(np.mean(g**lam))

    def ledger_error(self) -> float:
        """|kinetic + dissipated - injected - initial| / initial (should be round-off)."""
        total = self.kinetic_energy() + self.acc[0] - self.acc[1]
        return abs(total - self.initial_energy) / self.initial_energy

    @property
    def collisions(self) -> int:
        """Accepted collisions so far."""
        return int(self.acc[3])

    @property
    def candidates(self) -> int:
        """Proposed pairs so far."""
        return int(self.acc[4])


def run_gas_until(state: GasState, t_stop: float, injection: dict | None, inj_until: float):
    """Advance ``state`` to time ``t_stop`` (natural units)."""
    kind, gamma, temperature = 0, 0.0, 0.0
    if injection is not None:
        kind = 1 if injection["kind"] == "lottery" else 2
        gamma = float(injection["rate"]) / state.tau0  # rate per initial mean free time
        temperature = float(injection.get("temperature", 0.0))
    state.t = _run(
        state.u,
        state.m,
        state.tree,
        state.lam,
        state.p,
        state.t,
        t_stop,
        kind,
        gamma,
        temperature,
        inj_until,
        state.acc,
    )


def plain_rejection_rate(state: GasState, trials: int) -> tuple[int, float]:
    """Accepted collisions of plain acceptance-rejection (global bound) in ``trials`` trials.

    The bound is ``(2 max |u|)^lam``, the largest possible ``|g.n|^lam``.
    """
    umax = float(np.sqrt(np.max(np.sum(state.u * state.u, axis=1))))
    bound = (2 * umax) ** state.lam
    u = state.u.copy()
    return int(_plain(u, state.lam, state.p, trials, bound)), bound
