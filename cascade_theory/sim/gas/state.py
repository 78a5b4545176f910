"""The particles of one DSMC run: :class:`GasState` (velocities, speed classes, energy ledger).

:func:`run_gas_until` advances a state with the compiled kernel of
:mod:`~cascade_theory.sim.gas.kernels`.
"""

from __future__ import annotations

import numpy as np

from ...collision import CollisionModel, PaperModel
from .kernels import (
    ACC_CANDIDATES,
    ACC_COLLISIONS,
    ACC_COMPENSATION,
    ACC_DISSIPATED,
    ACC_INJECTED,
    ACC_SINCE_REBASE,
    ACC_SIZE,
    CARRY_PAUSED,
    CHUNK_EVENTS,
    KCLS,
    plain_kernel,
    run_kernel,
    seed_kernel,
    speed_squares_kernel,
    stream_state,
)
from .kinetics import gas_collision

__all__ = [
    "GasState",
    "plain_rejection_rate",
    "run_gas_until",
]


def _species_rows(n: int, fractions: tuple) -> np.ndarray:
    """Species index of each of n rows: counts ``round(x_k n)`` (largest remainders)."""
    raw = np.array(fractions) * n
    counts = np.floor(raw).astype(np.int64)
    for k in np.argsort(counts - raw)[: n - int(counts.sum())]:
        counts[k] += 1
    return np.repeat(np.arange(len(fractions)), counts).astype(float)


class GasState:
    """Particles, speed classes of the majorant and the energy ledger of one DSMC run.

    ``GasState(n, d, lam, r, seed)`` or ``GasState(n, model=PaperModel(d, lam, r),
    seed=seed)``; the collision parameter ``p`` and the rate constant
    ``c_lam = <|n_1|^lam>`` come from the collision model.  A model with a law
    of ``r`` draws ``r`` afresh at each collision; a species mixture gives each
    row a species (``round(x_k n)`` rows of species ``k``), masses in the rule,
    the energy and the momentum, and radii in the pair rate.

    Examples
    --------
    >>> s = GasState(100, 2, 1.0, 0.0, seed=1)
    >>> s.p, round(s.c_lam, 12)  # <|cos theta|> in 2D = 2/pi
    (0.5, 0.636619772368)
    """

    def __init__(
        self,
        n: int,
        d: int | None = None,
        lam: float | None = None,
        r: float | None = None,
        seed: int = 1,
        *,
        model: CollisionModel | None = None,
    ):
        model = model if model is not None else PaperModel(d, lam, r)
        kin = gas_collision(model)
        d = kin.d
        seed_kernel(seed)
        self.stream = stream_state(seed)  # the event loop's uniforms
        rng = np.random.default_rng(seed)
        u = rng.uniform(-1.0, 1.0, size=(n, d))  # Sec. VI: uniform on [-1, 1]
        self.model, self.kinetics = model, kin
        self.d, self.lam, self.p = d, kin.lam, kin.p
        self.initial_species = _species_rows(n, kin.fractions) if kin.species > 1 else None
        if self.initial_species is None:
            self.set_velocities(u - u.mean(axis=0))
        else:  # zero total momentum sum m u
            m = kin.masses[self.initial_species.astype(np.int64)][:, None]
            self.set_velocities(u - (m * u).sum(axis=0) / m.sum())
        self.c_lam = kin.c_lam
        self.tau0 = 1.0 / self.collision_frequency(rng)

    def set_velocities(self, u: np.ndarray, species: np.ndarray | None = None) -> None:
        """Replace the velocities (shape ``(N, d)``) and restart the clock and the ledger.

        In a mixture, ``species`` gives the species of each row (default: the
        initial assignment, rows of species 0 first).
        """
        n, d = u.shape
        mixture = self.kinetics.species > 1
        # rows: velocity (d), weight m = |u|^lam, class index[, species]; kept sorted by class
        width = d + 3 if mixture else d + 2
        self.x = np.zeros((n, width))
        self.classes = (
            np.zeros(KCLS),  # class bounds B_k
            np.zeros(KCLS + 1, np.int64),  # first row of each class
            np.zeros(KCLS + 1),  # Fenwick tree of the class totals (count x bound)
            np.zeros(KCLS, np.int64),  # scratch of the class sort
            np.zeros(n, np.int64),
            np.zeros((n, width)),
        )
        self.x[:, :d] = u
        self.x[:, d] = np.sum(u * u, axis=1) ** (self.lam / 2)
        if mixture:
            self.x[:, d + 2] = self.initial_species if species is None else species
        self.t = 0.0
        self.acc = np.zeros(ACC_SIZE)
        self.acc[ACC_SINCE_REBASE] = -1  # the classes are built at the first step
        self.initial_energy = self.kinetic_energy()
        self.initial_momentum = self.momentum()

    @property
    def u(self) -> np.ndarray:
        """The velocities, one row per particle (a view; rows are in class order)."""
        return self.x[:, : self.d]

    @property
    def species(self) -> np.ndarray:
        """Species index of each row (all 0 for one species; rows in class order)."""
        if self.x.shape[1] == self.d + 2:
            return np.zeros(len(self.x), np.int64)
        return self.x[:, self.d + 2].astype(np.int64)

    @property
    def masses(self) -> np.ndarray:
        """Mass of each row (all 1 for one species)."""
        return self.kinetics.masses[self.species]

    def speed_squares(self) -> np.ndarray:
        """``|u|^2`` of every particle (a new contiguous array; rows in class order)."""
        return speed_squares_kernel(self.x, self.d)

    def speeds(self) -> np.ndarray:
        """``|u|`` of every particle."""
        return np.sqrt(self.speed_squares())

    def kinetic_energy(self) -> float:
        """Total kinetic energy ``(1/2) sum m |u|^2`` (pairwise summation)."""
        if self.kinetics.species == 1:
            return 0.5 * float(np.sum(self.speed_squares()))
        return 0.5 * float(np.sum(self.masses * self.speed_squares()))

    def momentum(self) -> np.ndarray:
        """Total momentum ``sum m u``."""
        if self.kinetics.species == 1:
            return self.u.sum(axis=0)
        return (self.masses[:, None] * self.u).sum(axis=0)

    def collision_frequency(self, rng) -> float:
        """Mean collisions per particle per unit time (2 x pair events / N), estimated."""
        n, lam = len(self.u), self.lam
        k = min(200000, n * (n - 1) // 2)
        i = rng.integers(0, n, k)
        j = (i + rng.integers(1, n, k)) % n
        g = np.linalg.norm(self.u[i] - self.u[j], axis=1)
        if self.kinetics.species == 1:
            return (n - 1) / n * self.c_lam * float(np.mean(g**lam))
        sp = self.species
        factor = self.kinetics.rate_f[sp[i], sp[j]]
        return (n - 1) / n * self.c_lam * float(np.mean(factor * g**lam))

    def ledger_error(self) -> float:
        """|kinetic + dissipated - injected - initial| / initial (should be round-off)."""
        total = self.kinetic_energy() + self.dissipated - self.acc[ACC_INJECTED]
        return abs(total - self.initial_energy) / self.initial_energy

    @property
    def dissipated(self) -> float:
        """Energy dissipated in collisions so far (compensated sum)."""
        return float(self.acc[ACC_DISSIPATED] + self.acc[ACC_COMPENSATION])

    @property
    def collisions(self) -> int:
        """Accepted collisions so far."""
        return int(self.acc[ACC_COLLISIONS])

    @property
    def candidates(self) -> int:
        """Proposed pairs so far."""
        return int(self.acc[ACC_CANDIDATES])


def run_gas_until(
    state: GasState, t_stop: float, injection, inj_until: float, chunk: int | None = None
):
    """Advance ``state`` to time ``t_stop`` (natural units).

    ``injection`` is an :class:`~cascade_theory.sim.effects.Injection`, a dict
    with the same keys, or ``None``.  The kernel runs in calls of at most
    ``chunk`` events (default :data:`CHUNK_EVENTS`, a fraction of a second), so
    a KeyboardInterrupt is raised between two calls: ``state`` then holds a consistent gas at
    ``state.t < t_stop``.  The pieces continue one random stream: the result
    does not depend on ``chunk``.
    """
    kind, gamma, temperature = 0, 0.0, 0.0
    if injection is not None:
        kind = 1 if injection["kind"] == "lottery" else 2
        gamma = float(injection["rate"]) / state.tau0  # rate per initial mean free time
        temperature = float(injection.get("temperature", None) or 0.0)
    kin = state.kinetics
    chunk = CHUNK_EVENTS if chunk is None else chunk
    carry = np.zeros(3)
    scratch = np.zeros(state.d), np.zeros(state.d)
    while True:
        state.t = run_kernel(
            state.x,
            state.d,
            *state.classes,
            state.lam,
            state.c_lam,
            state.p,
            state.t,
            t_stop,
            kind,
            gamma,
            temperature,
            inj_until,
            state.acc,
            *scratch,
            kin.law_kind,
            kin.law_par,
            kin.masses,
            kin.rate_f,
            carry,
            int(chunk),
            state.stream,
        )
        if carry[CARRY_PAUSED] == 0.0:
            return


def plain_rejection_rate(state: GasState, trials: int) -> tuple[int, float]:
    """Accepted collisions of plain acceptance-rejection (global bound) in ``trials`` trials.

    The bound is ``(2 max |u|)^lam``, the largest possible ``|g.n|^lam``.
    """
    umax = float(np.sqrt(np.max(np.sum(state.u * state.u, axis=1))))
    bound = (2 * umax) ** state.lam
    x = state.x.copy()
    rs = state.stream.copy()  # the state's own stream stays where it was
    return int(plain_kernel(x, state.d, state.lam, state.p, trials, bound, rs)), bound
