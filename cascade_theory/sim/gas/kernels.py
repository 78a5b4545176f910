"""Nonlinear DSMC of the driven granular gas (Sec. VI), compiled with numba.

The Kac-type master process of the Boltzmann equation: every pair (i, j)
collides at rate ``(1/N) <|(u_i - u_j).n|^lam>_n`` with ``n`` uniform on the
sphere, and a collision applies Eq. (rule) to both particles (momentum
conserved to round-off, energy ``p(1-p) ((u_i - u_j).n)^2`` dissipated).

Majorant: speed classes (composition-rejection)
-----------------------------------------------
Plain acceptance-rejection bounds every pair by the largest relative speed,
and once the tail reaches ``V >> v0`` almost every trial is rejected (0.4% of
trials are accepted in the 2D hard-sphere benchmark).  Here the bound is per
pair: for ``0 < lam <= 1``,
``|g.n|^lam <= |g|^lam <= (|u_i| + |u_j|)^lam <= m_i + m_j``, ``m = |u|^lam``
(subadditivity of ``x^lam``).  Each particle sits in a speed class: class 0
holds ``m <= b``, class ``k >= 1`` holds ``b 2^((k-1)/4) < m <= B_k = b 2^(k/4)``
(quarter octaves, 128 classes; ``b`` is re-chosen from the mean weight every
``4N`` collisions and whenever a weight would leave the top class).  Proposing
``i`` with probability proportional to its class bound ``B_i`` (the class from a
Fenwick tree of the 128 class totals, then a uniform member) and ``j``
uniformly gives pairs with probability proportional to ``B_i + B_j``; accepting
with ``|g.n|^lam/(B_i + B_j)`` is exact, at a cost independent of ``N``.

For hard spheres (``lam = 1``) in ``d <= 3`` the normal is not drawn uniformly
and then thinned by ``|g.n|``: it is drawn directly from the density
``|g.n| / (c_1 |g|)`` (2D: ``sin`` of the angle to ``g`` uniform; 3D:
``cos^2`` uniform), the bound becomes ``c_1 (B_i + B_j)`` with
``c_1 = <|n_1|>`` and the pair is accepted with ``|g|/(B_i + B_j)``.  The
acceptance is 0.70 in the 2D benchmark (0.49 with the uniform normal).  The
particles are stored physically sorted by class (they are exchangeable), so a
draw touches one row of memory; a class change is one row swap per class
boundary crossed.  For Maxwell molecules (``lam = 0``) every uniform pair is
accepted and there are no classes.

Random numbers: the event loop draws its uniforms from a xoshiro256+ stream
whose state belongs to the gas (:func:`stream_state`, seeded by
``SeedSequence``; Blackman and Vigna 2021).  Numba's Mersenne twister cost
6.5 ns a number against 0.6 ns, half the time of a Maxwell-molecule collision
(measured).  The rare normal and Beta draws (injection at a temperature,
``d > 3`` directions, a Beta law of ``r``) come from numba's generator,
seeded by :func:`seed_kernel`.

Collision models (:func:`gas_collision`): the paper's; ``r`` drawn afresh at
each collision from a uniform, Beta or finite law (the rate does not depend on
``r``, so the majorant is unchanged and the drawn ``r`` enters both the rule and
the energy ledger); a species mixture, where each row carries its species, a
collision applies the two-body inelastic rule with masses (momentum conserved,
``(1/2) mu (1 - r^2) (g.n)^2`` dissipated) and the pair rate carries
``((R_a + R_b)/2)^(d-1)``: the majorant is multiplied by the largest such factor
and a pair is accepted with its share, so it stays exact.

The kernel runs in calls of at most :data:`CHUNK_EVENTS` events, so Ctrl-C is
seen within a fraction of a second; a call that pauses saves the loop state
(pending injection time, bound total) and the next call continues the same
random stream, so seeded results do not depend on the chunk size.

Injection (only if the scene asks), a Poisson clock of rate ``gamma N``:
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

from ..fenwick import fenwick_add, tree_total

__all__ = [
    "ACC_AWARDED",
    "ACC_CANDIDATES",
    "ACC_COLLISIONS",
    "ACC_COMPENSATION",
    "ACC_DISSIPATED",
    "ACC_INJECTED",
    "ACC_INJECTIONS",
    "ACC_LOSS_COUNTER",
    "ACC_SINCE_REBASE",
    "ACC_SIZE",
    "CARRY_PAUSED",
    "CARRY_TOTAL",
    "CARRY_T_INJ",
    "CHUNK_EVENTS",
    "KCLS",
    "LAW_BETA",
    "LAW_FINITE",
    "LAW_POINT",
    "LAW_UNIFORM",
    "QCLS",
    "apply_rule",
    "plain_kernel",
    "run_kernel",
    "seed_kernel",
    "speed_squares_kernel",
    "stream_state",
    "uniforms",
]

QCLS = 4  # classes per octave of m = |u|^lam
KCLS = 128  # number of classes

# Slots of the accumulator array ``acc`` shared by the kernel and GasState (numba
# reads module-level integers as compile-time constants).
ACC_DISSIPATED = 0  # energy dissipated in collisions (compensated sum, with ACC_COMPENSATION)
ACC_INJECTED = 1  # energy injected
ACC_LOSS_COUNTER = 2  # energy lost since the last lottery award
ACC_COLLISIONS = 3  # accepted collisions
ACC_CANDIDATES = 4  # proposed pairs
ACC_INJECTIONS = 5  # injection events
ACC_AWARDED = 6  # sum of the injected energies (lottery awards)
ACC_SINCE_REBASE = 7  # collisions since the classes were rebuilt (-1: never built)
ACC_COMPENSATION = 8  # Kahan-Babuska compensation of ACC_DISSIPATED
ACC_SIZE = 9

# Slots of the ``carry`` array of a paused kernel call (see _run).
CARRY_T_INJ = 0  # the pending injection time
CARRY_TOTAL = 1  # the total of the class bounds
CARRY_PAUSED = 2  # 1: the call paused before t_stop and resumes from the slots above
CHUNK_EVENTS = 1 << 19  # events per kernel call: a fraction of a second, so Ctrl-C is seen

# Laws of r in the kernel (law_kind).
LAW_POINT = 0
LAW_UNIFORM = 1
LAW_BETA = 2
LAW_FINITE = 3


@njit(cache=True)
def seed_kernel(seed):
    """Seed numba's random stream (the kernels' rare normal and Beta draws come from it)."""
    np.random.seed(seed)


def stream_state(seed: int) -> np.ndarray:
    """The four 64-bit words of a kernel stream (xoshiro256+), from ``SeedSequence(seed)``.

    The words come from the sequence's first spawned child: the root's own words
    seed ``np.random.default_rng(seed)`` (the initial velocities), and the two
    generators get independent material.

    Examples
    --------
    >>> s = stream_state(1)
    >>> s.dtype, s.shape, bool(s.any())
    (dtype('uint64'), (4,), True)
    """
    words = np.random.SeedSequence(seed).spawn(1)[0].generate_state(4, np.uint64)
    if not words.any():  # the one state xoshiro cannot leave (probability 2^-256)
        raise ValueError(f"seed = {seed} gives the all-zero stream state")
    return words


@njit(cache=True, inline="always")
def _rotl(v, k):
    return (v << np.uint64(k)) | (v >> np.uint64(64 - k))


@njit(cache=True, inline="always")
def _uniform(rs):
    """A double uniform on [0, 1) from the stream ``rs`` (xoshiro256+, its 53 high bits).

    Blackman and Vigna's generator for floating-point numbers: ten times the
    speed of numba's Mersenne twister in the event loop (measured 0.6 ns a
    number against 6.5 ns), with a state that belongs to the gas.
    """
    s0, s1, s2, s3 = rs[0], rs[1], rs[2], rs[3]
    result = s0 + s3
    t = s1 << np.uint64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, 45)
    rs[0], rs[1], rs[2], rs[3] = s0, s1, s2, s3
    return (result >> np.uint64(11)) * (1.0 / 9007199254740992.0)


def uniforms(rs: np.ndarray, k: int) -> np.ndarray:
    """``k`` draws of the kernel stream ``rs`` (advanced in place), for tests.

    Examples
    --------
    >>> u = uniforms(stream_state(1), 1000)
    >>> bool(0.0 <= u.min() and u.max() < 1.0)
    True
    """
    return _uniforms(rs, int(k))


@njit(cache=True)
def _uniforms(rs, k):
    out = np.empty(k)
    for i in range(k):
        out[i] = _uniform(rs)
    return out


@njit(cache=True, inline="always")
def _exponential(rate, rs):
    if rate <= 0.0:
        return math.inf
    return -math.log(1.0 - _uniform(rs)) / rate


@njit(cache=True, inline="always")
def _unit_vector(d, out, rs):
    if d == 1:
        out[0] = 1.0 if _uniform(rs) < 0.5 else -1.0
        return
    if d == 2:
        angle = 2.0 * math.pi * _uniform(rs)
        out[0] = math.cos(angle)
        out[1] = math.sin(angle)
        return
    if d == 3:  # Archimedes: z uniform on [-1, 1]
        z = 2.0 * _uniform(rs) - 1.0
        angle = 2.0 * math.pi * _uniform(rs)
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


@njit(cache=True, inline="always")
def _partner(n, i, rs):
    """A row uniform among the n - 1 others than i."""
    j = int(_uniform(rs) * (n - 1))
    return j + 1 if j >= i else j


@njit(cache=True, inline="always")
def _normal_relative(x, d, i, j, nvec, rs):
    """(u_i - u_j).n for a fresh uniform unit vector n (stored in nvec)."""
    _unit_vector(d, nvec, rs)
    gn = 0.0
    for c in range(d):
        gn += (x[i, c] - x[j, c]) * nvec[c]
    return gn


@njit(cache=True, inline="always")
def _normal_weighted(x, d, i, j, nvec, g, rs):
    """Hard spheres, d <= 3: n drawn with density proportional to |g.n|; returns (g.n, |g|)."""
    gg = 0.0
    for c in range(d):
        g[c] = x[i, c] - x[j, c]
        gg += g[c] * g[c]
    gabs = math.sqrt(gg)
    if d == 1 or gabs == 0.0:
        nvec[0] = 1.0
        for c in range(1, d):
            nvec[c] = 0.0
        return g[0], gabs
    for c in range(d):
        g[c] /= gabs
    if d == 2:  # angle to g with density cos(theta)/2 on (-pi/2, pi/2): sin(theta) uniform
        s = 2.0 * _uniform(rs) - 1.0
        co = math.sqrt(1.0 - s * s)
        nvec[0] = co * g[0] - s * g[1]
        nvec[1] = co * g[1] + s * g[0]
        return gabs * co, gabs
    # d == 3: cos(theta) = sqrt(U) has density 2 cos(theta) on the hemisphere around g
    co = math.sqrt(_uniform(rs))
    si = math.sqrt(1.0 - co * co)
    phi = 2.0 * math.pi * _uniform(rs)
    a0, a1 = (1.0, 0.0) if abs(g[0]) < 0.6 else (0.0, 1.0)  # an axis not along g
    e10, e11, e12 = -g[2] * a1, g[2] * a0, g[0] * a1 - g[1] * a0  # g x a, then normalised
    norm = math.sqrt(e10 * e10 + e11 * e11 + e12 * e12)
    e10, e11, e12 = e10 / norm, e11 / norm, e12 / norm
    e20 = g[1] * e12 - g[2] * e11  # g x e1
    e21 = g[2] * e10 - g[0] * e12
    e22 = g[0] * e11 - g[1] * e10
    cp, sp = si * math.cos(phi), si * math.sin(phi)
    nvec[0] = co * g[0] + cp * e10 + sp * e20
    nvec[1] = co * g[1] + cp * e11 + sp * e21
    nvec[2] = co * g[2] + cp * e12 + sp * e22
    return gabs * co, gabs


@njit(cache=True, inline="always")
def _apply_rule(x, d, i, j, gn, nvec, q1):
    """Eq. (rule) on rows i and j: ``u_i -= (1 - p)(g.n) n``, ``u_j += (1 - p)(g.n) n``.

    ``gn = (u_i - u_j).n`` and ``q1 = 1 - p``; momentum is conserved term by term.
    """
    for c in range(d):  # Eq. (rule)
        delta = q1 * gn * nvec[c]
        x[i, c] -= delta
        x[j, c] += delta


def apply_rule(u: np.ndarray, i: int, j: int, n: np.ndarray, p: float) -> None:
    """The gas kernel's Eq. (rule) on rows ``i``, ``j`` of ``u`` (in place), for tests.

    Examples
    --------
    >>> u = np.array([[1.0, 0.0], [0.0, 0.0]])
    >>> apply_rule(u, 0, 1, np.array([1.0, 0.0]), 0.5)
    >>> u.tolist()
    [[0.5, 0.0], [0.5, 0.0]]
    """
    d = u.shape[1]
    n = np.ascontiguousarray(n, dtype=float)
    gn = float(np.dot(u[i] - u[j], n))
    _apply_rule(u, d, i, j, gn, n, 1.0 - p)


@njit(cache=True, inline="always")
def _speed_pow(x, d, i, lam):
    s = 0.0
    for k in range(d):
        s += x[i, k] * x[i, k]
    if lam == 1.0:
        return math.sqrt(s)
    return s ** (lam / 2)


@njit(cache=True)
def _kick(x, d, i, j, energy, nvec, rs):
    """Add kinetic energy ``energy`` to the pair (i, j), conserving momentum exactly.

    Particle i gets ``+delta e`` and j gets ``-delta e`` along a random unit vector
    e; ``delta^2 + delta (u_i - u_j).e = energy`` fixes ``delta >= 0``.
    """
    _unit_vector(d, nvec, rs)
    c = 0.0
    for k in range(d):
        c += (x[i, k] - x[j, k]) * nvec[k]
    delta = 0.5 * (-c + math.sqrt(c * c + 4.0 * energy))
    for k in range(d):
        x[i, k] += delta * nvec[k]
        x[j, k] -= delta * nvec[k]


@njit(cache=True, inline="always")
def _class_index(w, bounds):
    if w <= bounds[0]:
        return 0
    k = max(math.floor(QCLS * math.log2(w / bounds[0])) + 1, 1)
    while k < KCLS and w > bounds[k]:  # guard the rounding of log2 at a class edge
        k += 1
    while k > 1 and w <= bounds[k - 1]:
        k -= 1
    return k


@njit(cache=True)
def _rebase(x, d, bounds, start, tree, count, cls, old):
    """Re-choose the class scale, sort the rows of x by class; returns the total of the bounds.

    Row layout: the d velocity components, then m = |u|^lam, then the class index
    (then, in a mixture, the species index).
    The scale b is a power of two 2^12 below the mean weight, raised if needed so
    that the largest weight fits in the top class.  The sort is stable; count, cls
    and old are scratch (nothing is allocated: see _run).
    """
    n = x.shape[0]
    mean = 0.0
    top = 0.0
    for i in range(n):
        mean += x[i, d]
        top = max(top, x[i, d])
    mean /= n
    b = 2.0 ** (math.floor(math.log2(mean)) - 12) if mean > 0.0 else 1.0
    if top > 0.0:
        b = max(b, 2.0 ** (math.ceil(math.log2(top)) - (KCLS - 2) / QCLS))
    bounds[0] = b
    for k in range(1, KCLS):
        bounds[k] = b * 2.0 ** (k / QCLS)
    for k in range(KCLS):
        count[k] = 0
    for i in range(n):
        cls[i] = _class_index(x[i, d], bounds)
        count[cls[i]] += 1
    start[0] = 0
    for k in range(KCLS):
        start[k + 1] = start[k] + count[k]
    width = x.shape[1]  # d + 2, or d + 3 with the species column
    for i in range(n):
        for c in range(width):
            old[i, c] = x[i, c]
    for k in range(KCLS):
        count[k] = start[k]  # now the next free row of each class
    for i in range(n):
        r = count[cls[i]]
        count[cls[i]] += 1
        for c in range(width):
            x[r, c] = old[i, c]
        x[r, d + 1] = cls[i]
    for k in range(KCLS + 1):
        tree[k] = 0.0
    total = 0.0
    for k in range(KCLS):
        wk = (start[k + 1] - start[k]) * bounds[k]
        fenwick_add(tree, k, wk)
        total += wk
    return total


@njit(cache=True, inline="always")
def _swap_rows(x, a, b):
    for c in range(x.shape[1]):
        x[a, c], x[b, c] = x[b, c], x[a, c]


@njit(cache=True, inline="always")
def _reclass(x, d, r, track, bounds, start, tree):
    """Move row r to the class of its weight x[r, d]; returns (new r, new track, bound change).

    The class is found by walking from the old one, one row swap per class
    boundary crossed (a collision moves a particle by about three classes, fewer
    steps than a logarithm costs); ``track`` is another row whose new position the
    caller needs.  The change is nan if the weight is above the top class (the
    caller rebases).
    """
    w = x[r, d]
    k0 = int(x[r, d + 1])
    if w > bounds[KCLS - 1]:
        return r, track, math.nan
    k = k0
    while w > bounds[k]:  # up: to the end of segment k, which then becomes the head of k + 1
        t = start[k + 1] - 1
        _swap_rows(x, r, t)
        if track == t:
            track = r
        r = t
        start[k + 1] -= 1
        k += 1
    while k > 0 and w <= bounds[k - 1]:  # down: to the head of k, then the end of k - 1
        t = start[k]
        _swap_rows(x, r, t)
        if track == t:
            track = r
        r = t
        start[k] += 1
        k -= 1
    if k == k0:
        return r, track, 0.0
    fenwick_add(tree, k0, -bounds[k0])
    fenwick_add(tree, k, bounds[k])
    x[r, d + 1] = k
    return r, track, bounds[k] - bounds[k0]


@njit(cache=True, inline="always")
def _draw_by_class(start, tree, total, rs):
    """A row with probability proportional to its class bound.

    The class comes from the Fenwick tree of class totals (a branch-free walk:
    linear scans over group totals measured 58 ns a draw against 14 ns).
    """
    # fenwick_find's walk, for the fixed KCLS = 2^7 leaves: with the size a
    # compile-time constant the walk unrolls (4% faster overall, measured)
    target = _uniform(rs) * total
    k = 0
    step = KCLS // 2
    while step > 0:
        value = tree[k + step]
        take = value <= target
        target -= value * take
        k += step * take
        step //= 2
    while start[k + 1] == start[k]:  # an empty class hit through round-off: next one down
        k = k - 1 if k > 0 else KCLS - 1
    return start[k] + int(_uniform(rs) * (start[k + 1] - start[k]))


@njit(cache=True, inline="always")
def _update_pair(x, d, lam, i, j, bounds, start, tree):
    """New weights and classes of rows i and j; returns the bound change (nan: rebase)."""
    x[i, d] = _speed_pow(x, d, i, lam)
    x[j, d] = _speed_pow(x, d, j, lam)
    i, j, si = _reclass(x, d, i, j, bounds, start, tree)
    j, i, sj = _reclass(x, d, j, i, bounds, start, tree)
    return si + sj


@njit(cache=True, inline="always")
def _draw_r(kind, par, rs):
    """A restitution coefficient from the law ``kind`` (LAW_*) with parameters ``par``."""
    if kind == LAW_UNIFORM:  # par = (lo, hi)
        return par[0] + (par[1] - par[0]) * _uniform(rs)
    if kind == LAW_BETA:  # par = (a, b)
        return np.random.beta(par[0], par[1])
    # LAW_FINITE: par = (K, r_0 .. r_K-1, cumulative weights w_0 .. w_0 + .. + w_K-1)
    k_max = int(par[0])
    u = _uniform(rs)
    k = 0
    while k < k_max - 1 and u >= par[1 + k_max + k]:
        k += 1
    return par[1 + k]


@njit(cache=True, inline="always")
def _apply_masses(x, d, i, j, gn, nvec, r, mi, mj):
    """Two-body inelastic rule with masses; returns the energy dissipated.

    ``u_i -= (1 + r) m_j/(m_i + m_j) (g.n) n``, ``u_j += (1 + r) m_i/(m_i + m_j) (g.n) n``
    (equal masses: Eq. (rule) with ``1 - p = (1 + r)/2``); the normal relative
    velocity becomes ``-r g.n``, momentum ``m_i u_i + m_j u_j`` is conserved and
    ``(1/2) mu (1 - r^2) (g.n)^2`` is lost, ``mu = m_i m_j/(m_i + m_j)``.
    """
    total = mi + mj
    ki = (1.0 + r) * mj / total * gn
    kj = (1.0 + r) * mi / total * gn
    for c in range(d):
        x[i, c] -= ki * nvec[c]
        x[j, c] += kj * nvec[c]
    return 0.5 * (mi * mj / total) * (1.0 - r * r) * gn * gn


@njit(cache=True)
def _kick_masses(x, d, i, j, energy, nvec, mi, mj, rs):
    """:func:`_kick` with masses: ``u_i += delta e/m_i``, ``u_j -= delta e/m_j``.

    ``delta^2/(2 mu) + delta (u_i - u_j).e = energy`` fixes ``delta >= 0``.
    """
    _unit_vector(d, nvec, rs)
    c = 0.0
    for k in range(d):
        c += (x[i, k] - x[j, k]) * nvec[k]
    mu = mi * mj / (mi + mj)
    delta = mu * (-c + math.sqrt(c * c + 2.0 * energy / mu))
    for k in range(d):
        x[i, k] += delta * nvec[k] / mi
        x[j, k] -= delta * nvec[k] / mj


# No reference counting in the hot loop: with numba's runtime (NRT) on, the arrays
# passed to the inlined helpers are increfed and decrefed with atomic instructions
# on every trial, 41% of the run time in a perf profile (NRT_incref/NRT_decref).
# The loop allocates nothing (scratch comes from the caller), so the runtime is
# not needed; numba refuses at compile time anything that would need it.
# Measured, 2D hard spheres, N = 1e5: 3.2e6 -> 4.1e6 collisions/s.
# Longer than 60 lines: one event loop that numba compiles as a whole; its steps are
# already inlined helpers, and the remaining branches share the loop's local state.
@njit(cache=True, _nrt=False)
def run_kernel(
    x,
    d,
    bounds,
    start,
    tree,
    count,
    cls,
    old,
    lam,
    c_lam,
    p,
    t,
    t_stop,
    inj_kind,
    gamma,
    temperature,
    inj_until,
    acc,
    nvec,
    g,
    law_kind,
    law_par,
    masses,
    rate_f,
    carry,
    budget,
    rs,
):
    """Advance to t_stop, or pause after ``budget`` events.

    x: rows (velocity, m, class[, species]); bounds, start, tree: the speed
    classes (count, cls, old: scratch of the class sort); nvec, g: scratch
    vectors of length d.  acc: the accumulators, indexed by the ACC_* slots.
    law_kind, law_par: the law of r (LAW_*; LAW_POINT uses p).  masses,
    rate_f: per species, the mass and the pair-rate factor
    ``((R_a + R_b)/2)^(d-1)`` over its maximum (used only with a species column).
    carry: (pending injection time, bound total, paused flag).  A pause saves the
    loop's state at the top of an iteration, so a resumed call continues the
    same random stream as one uninterrupted call; the returned time is then
    below t_stop and carry[CARRY_PAUSED] = 1.  rs: the state of the stream
    (:func:`stream_state`), advanced in place.
    """
    n = x.shape[0]
    q1 = 1.0 - p
    r_fixed = 1.0 - 2.0 * p
    mixture = x.shape[1] > d + 2
    thin = False  # some pairs collide below the majorant: thin them
    for a in range(rate_f.shape[0]):
        for b in range(rate_f.shape[1]):
            thin = thin or rate_f[a, b] < 1.0
    direct = lam == 1.0 and d <= 3  # n drawn weighted by |g.n|: bound c_lam (B_i + B_j)
    inj_rate = n * gamma if inj_kind > 0 else 0.0
    total = 0.0
    if carry[CARRY_PAUSED] > 0.0:  # resume a paused call exactly where it stopped
        t_inj = carry[CARRY_T_INJ]
        total = carry[CARRY_TOTAL]
        carry[CARRY_PAUSED] = 0.0
    else:
        if lam != 0.0:
            if acc[ACC_SINCE_REBASE] < 0:  # fresh velocities: sort them into classes
                total = _rebase(x, d, bounds, start, tree, count, cls, old)
                acc[ACC_SINCE_REBASE] = 0
            else:  # the classes persist between calls; the total is the tree's
                total = tree_total(tree)
        t_inj = t + _exponential(inj_rate, rs)  # the injection clock (memoryless: fresh per call)
    events = 0
    while True:
        if events >= budget:
            carry[CARRY_T_INJ] = t_inj
            carry[CARRY_TOTAL] = total
            carry[CARRY_PAUSED] = 1.0
            return t
        events += 1
        if lam == 0.0:
            coll_rate = (n - 1) / 2.0
        elif direct:
            coll_rate = (n - 1) / n * c_lam * total
        else:
            coll_rate = (n - 1) / n * total
        t_coll = t + _exponential(coll_rate, rs)
        if t_inj < t_coll and t_inj < inj_until and t_inj < t_stop:
            t = t_inj  # the pending collision clock is dropped: memoryless, rate changes
            k = int(_uniform(rs) * n)
            kk = _partner(n, k, rs)
            if inj_kind == 1:  # lottery: award the loss counter
                energy = acc[ACC_LOSS_COUNTER]
                acc[ACC_LOSS_COUNTER] = 0.0
            else:  # maxwellian: T chi^2_d / 2
                energy = 0.0
                for _ in range(d):
                    z = np.random.normal()
                    energy += 0.5 * temperature * z * z
            if mixture:
                mk, mkk = masses[int(x[k, d + 2])], masses[int(x[kk, d + 2])]
                _kick_masses(x, d, k, kk, energy, nvec, mk, mkk, rs)
            else:
                _kick(x, d, k, kk, energy, nvec, rs)
            acc[ACC_INJECTED] += energy
            acc[ACC_INJECTIONS] += 1
            acc[ACC_AWARDED] += energy
            if lam != 0.0:
                step = _update_pair(x, d, lam, k, kk, bounds, start, tree)
                if math.isnan(step):
                    total = _rebase(x, d, bounds, start, tree, count, cls, old)
                else:
                    total += step
            t_inj = t + _exponential(inj_rate, rs)
            continue
        if t_coll >= t_stop:
            return t_stop
        t = t_coll
        acc[ACC_CANDIDATES] += 1
        if lam == 0.0:
            i = int(_uniform(rs) * n)
            j = _partner(n, i, rs)
            gn = _normal_relative(x, d, i, j, nvec, rs)
            if thin and _uniform(rs) >= rate_f[int(x[i, d + 2]), int(x[j, d + 2])]:
                continue
        else:
            i = _draw_by_class(start, tree, total, rs)
            j = _partner(n, i, rs)
            bound = bounds[int(x[i, d + 1])] + bounds[int(x[j, d + 1])]
            f = rate_f[int(x[i, d + 2]), int(x[j, d + 2])] if thin else 1.0
            if direct:
                gn, gabs = _normal_weighted(x, d, i, j, nvec, g, rs)
                if _uniform(rs) * bound >= f * gabs:
                    continue
            else:
                gn = _normal_relative(x, d, i, j, nvec, rs)
                if _uniform(rs) * bound >= f * abs(gn) ** lam:
                    continue
        if law_kind == LAW_POINT:
            pp, qq, rr = p, q1, r_fixed
        else:  # r drawn afresh for this collision
            rr = _draw_r(law_kind, law_par, rs)
            pp = 0.5 * (1.0 - rr)
            qq = 1.0 - pp
        if mixture:
            mi, mj = masses[int(x[i, d + 2])], masses[int(x[j, d + 2])]
            loss = _apply_masses(x, d, i, j, gn, nvec, rr, mi, mj)
        else:
            _apply_rule(x, d, i, j, gn, nvec, qq)
            loss = pp * qq * gn * gn  # Eq. (rule): p (1 - p) (g.n)^2
        total_loss = acc[ACC_DISSIPATED] + loss  # compensated (Kahan-Babuska) sum: 1e9 small terms
        acc[ACC_COMPENSATION] += (acc[ACC_DISSIPATED] - total_loss) + loss
        acc[ACC_DISSIPATED] = total_loss
        acc[ACC_LOSS_COUNTER] += loss
        acc[ACC_COLLISIONS] += 1
        if lam != 0.0:
            step = _update_pair(x, d, lam, i, j, bounds, start, tree)
            acc[ACC_SINCE_REBASE] += 1
            if math.isnan(step) or acc[ACC_SINCE_REBASE] >= 4 * n:
                # a new scale (the gas heats or cools), and no drift of the float sums
                total = _rebase(x, d, bounds, start, tree, count, cls, old)
                acc[ACC_SINCE_REBASE] = 0
            else:
                total += step


@njit(cache=True)
def speed_squares_kernel(x, d):
    """``|u|^2`` of every row of ``x`` (its first ``d`` columns), a new array."""
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        s = 0.0
        for c in range(d):
            s += x[i, c] * x[i, c]
        out[i] = s
    return out


@njit(cache=True)
def plain_kernel(x, d, lam, p, n_trials, bound, rs):
    """Plain acceptance-rejection with one global bound: accepted collisions in n_trials."""
    n = x.shape[0]
    nvec = np.zeros(d)
    q1 = 1.0 - p
    accepted = 0
    for _ in range(n_trials):
        i = int(_uniform(rs) * n)
        j = _partner(n, i, rs)
        gn = _normal_relative(x, d, i, j, nvec, rs)
        if _uniform(rs) * bound >= abs(gn) ** lam:
            continue
        _apply_rule(x, d, i, j, gn, nvec, q1)
        accepted += 1
    return accepted
