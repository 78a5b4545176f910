"""Polydisperse mixtures: K species of masses m_k, number fractions x_k and radii R_k, one r.

Issue 14, model 3.  A projectile of species ``k`` and velocity ``u`` meets a
target of species ``j`` at rest (the limit behind Eq. (be-a)).  Momentum
conservation and the restitution law along the impact direction ``n`` give
(:func:`species_stretching_expressions`, derived with sympy)

    target:      (1 + r) m_k/(m_k + m_j) (u . n) n,
    projectile:  u - (u . n) n + (m_k - r m_j)/(m_k + m_j) (u . n) n,

so the stretch factors of Eq. (cp) become ``alpha_kj = a_kj mu^(1/2)`` (the
target, which becomes a species-``j`` particle) and
``beta_kj = [1 - (1 - c_kj^2) mu]^(1/2)`` (the projectile, still species
``k``), with ``a_kj = (1 + r) m_k/(m_k + m_j)`` and
``c_kj = (m_k - r m_j)/(m_k + m_j)``; equal masses give Eq. (sp) with
``a = 1 - p``, ``c = p``.  The rate is ``nu_kj v^lam mu^(lam/2)`` with
``nu_kj = x_j ((R_k + R_j)/2)^(d-1)``.

The tail equations
------------------
Let ``n_k(v)`` be the tail density of species ``k`` (``f_k`` of Eq. (lbe)
times ``x_k``).  Species ``k`` gains from its own projectiles continuing
(``beta_kj``, any target ``j``) and from its particles struck as targets by
projectiles of any species ``j`` (``alpha_jk``), and loses at rate
``R_k v^lam``, ``R_k = sum_j nu_kj <mu^(lam/2)>``:

    dn_k/dt = < v^lam mu^(lam/2) [ sum_j nu_kj beta_kj^-(d+lam) n_k(v/beta_kj)
              + sum_j nu_jk alpha_jk^-(d+lam) n_j(v/alpha_jk) - sum_j nu_kj n_k(v) ] >.

With ``n_k = A_k v^-sigma`` and ``s = sigma - d - lam`` this is ``M(s) A = 0``,

    M_kj(s) = delta_kj sum_l nu_kl <mu^(lam/2) (beta_kl^s - 1)> + nu_jk <mu^(lam/2) alpha_jk^s>,

and ``M = (T^T - 1) R`` with the transfer matrix ``T_kj(s)`` of a species-``k``
line: the expected ``sum (child speed/v)^s`` over its children of species
``j`` in one event (:meth:`SpeciesMixture.transfer_matrix_mp`).  The averages
have closed forms: ``<mu^(lam/2) alpha^s>/<mu^(lam/2)>`` is ``a^s`` times the
Gamma ratio of Eq. (main), and ``<mu^(lam/2) beta^s>/<mu^(lam/2)>`` is its
``2F1(-s/2, (lam+1)/2; (d+lam)/2; 1 - c^2)``.

Results (proofs in docs/mixtures.md)
------------------------------------
* ``T(s)`` is positive, so (Perron-Frobenius) the only non-negative null
  vector of ``M(s)`` belongs to its Perron root: **all species share one
  sigma**, the root of ``G(s) = rho(T(s)) - 1``, and the amplitudes are
  fixed up to one overall factor, ``A ~ R^-1 y`` with ``y`` the Perron vector
  of ``T(s)^T`` (:meth:`SpeciesMixture.amplitudes`).
* With the masses as test vector (Collatz-Wielandt), momentum conservation
  gives ``rho(T(1)) >= 1`` and energy loss ``rho(T(2)) < 1``: **the bounds
  d + 1 + lam <= sigma <= d + 2 + lam survive**, although a heavy projectile
  gives a light target up to ``1 + r`` times its own speed.
* ``rho(T(s))`` is log-convex (Kingman) and tends to 0 as ``s -> oo``: in the
  similar matrix ``m_k^(-s/2) T_kj m_j^(s/2)`` every target factor becomes
  ``(1 + r) (m_k m_j)^(1/2)/(m_k + m_j) <= (1 + r)/2 < 1``.  So ``G`` is
  strictly decreasing for all ``s > 0``: one root, no second one.  Stretches
  above 1 change the cascade, not the exponent: a line can climb above the
  source, but only along a chain of ever lighter species, so never by more
  than ``(1 + r)^(K-1)``.
* One species, or equal masses (any radii, any fractions), give
  ``T = b I + a P`` with ``P`` stochastic, so ``G`` is Eq. (root) itself.
* In 1D, ``sigma = 2 + lam`` holds only when no projectile bounces back
  (``m_k >= r m_j`` for all pairs); otherwise ``1 < s < 2``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..core.params import ParameterError, Params, exact
from ..core.precision import VerificationError, arb_workdps, to_arb, to_mpf
from .averages import mean_rate_weight
from .impact import impact_average_mp
from .main_equation import arb_to_mpf, hyp2f1_arb
from .model import CollisionModel, CostHint, ParamsModel, gas_runs, gas_view

__all__ = [
    "SpeciesMixture",
    "perron_root_bounds_arb",
    "species_stretching_expressions",
]


@functools.cache
def species_stretching_expressions():
    """Derive the normal factors ``(a, c)`` of target and projectile with sympy.

    Projectile of mass ``m1`` with normal velocity ``g`` (the component of ``u``
    along ``n``), target of mass ``m2`` at rest.  Momentum conservation
    ``m1 g = m1 v1 + m2 v2`` and the restitution law ``v1 - v2 = -r g`` fix the
    outgoing normal velocities ``v2 = a g`` (target) and ``v1 = c g``
    (projectile); the tangential part of the projectile is unchanged.

    Returns
    -------
    tuple of sympy.Expr
        ``(a, c)`` in the symbols ``m1, m2, r``.

    Examples
    --------
    >>> a, c = species_stretching_expressions()
    >>> a
    m1*(r + 1)/(m1 + m2)
    >>> import sympy
    >>> m1, m2, r = sympy.symbols("m1 m2 r", positive=True)
    >>> sympy.simplify(c - (m1 - r * m2) / (m1 + m2))
    0
    >>> sympy.simplify(a.subs(m2, m1) - (1 - (1 - r) / 2))  # equal masses: 1 - p (Eq. (sp))
    0
    """
    import sympy

    m1, m2, r, g = sympy.symbols("m1 m2 r g", positive=True)
    v1, v2 = sympy.symbols("v1 v2")
    sol = sympy.solve([m1 * g - m1 * v1 - m2 * v2, v1 - v2 + r * g], [v1, v2], dict=True)[0]
    a = sympy.factor(sol[v2] / g)
    c = sympy.factor(sol[v1] / g)
    return a, c


def _positive_list(values: Sequence[object], name: str, size: int | None) -> tuple[Fraction, ...]:
    values = list(values)
    if not values or (size is not None and len(values) != size):
        want = "a non-empty list" if size is None else f"{size} values, one per species"
        raise ParameterError(name, values, want)
    out = tuple(exact(v, name) for v in values)
    if any(v <= 0 for v in out):
        raise ParameterError(name, values, "positive numbers (each > 0)")
    return out


class SpeciesMixture(ParamsModel):
    """A polydisperse mixture: masses, number fractions and radii of K species, one ``r``.

    Parameters
    ----------
    d, lam, r : number
        As for :class:`~cascade_theory.core.params.Params` (exact; strings are decimals).
    masses : sequence of numbers
        ``m_k > 0``.
    fractions : sequence of numbers
        Number fractions ``x_k > 0`` summing to exactly 1 (use decimal strings).
    radii : sequence of numbers, optional
        ``R_k > 0``; equal radii by default.

    Examples
    --------
    >>> m = SpeciesMixture(3, 1, "0.5", masses=[1, 10], fractions=["0.3", "0.7"])
    >>> m.as_dict()["fractions"]
    ['3/10', '7/10']
    >>> m.target_factor(1, 0)  # heavy projectile, light target: (1 + r) 10/11 > 1
    Fraction(15, 11)
    """

    name = "species-mixture"
    title = "a mixture of particle species"

    def __init__(
        self,
        d: object,
        lam: object,
        r: object,
        masses: Sequence[object],
        fractions: Sequence[object],
        radii: Sequence[object] | None = None,
    ) -> None:
        self.params = Params(d, lam, r)
        self.masses = _positive_list(masses, "masses", None)
        K = len(self.masses)
        self.fractions = _positive_list(fractions, "fractions", K)
        if sum(self.fractions) != 1:
            raise ParameterError(
                "fractions", list(fractions), "number fractions summing to exactly 1",
                f"they sum to {sum(self.fractions)}; give exact decimals such as '0.3'",
            )  # fmt: skip
        self.radii = _positive_list([1] * K if radii is None else radii, "radii", K)
        self.K = K
        self._cache: dict[int, tuple] = {}

    def __repr__(self) -> str:
        show = lambda xs: "[" + ", ".join(str(x) for x in xs) + "]"  # noqa: E731
        return (
            f"SpeciesMixture(d={self.d}, lam={self.lam}, r={self.r}, masses={show(self.masses)}, "
            f"fractions={show(self.fractions)}, radii={show(self.radii)})"
        )

    def target_factor(self, k: int, j: int) -> Fraction:
        """``a_kj = (1 + r) m_k/(m_k + m_j)``: the struck target's share of ``u . n``."""
        m_k, m_j = self.masses[k], self.masses[j]
        return (1 + self.r) * m_k / (m_k + m_j)

    def projectile_factor(self, k: int, j: int) -> Fraction:
        """``c_kj = (m_k - r m_j)/(m_k + m_j)``: the projectile's kept share of ``u . n``."""
        m_k, m_j = self.masses[k], self.masses[j]
        return (m_k - self.r * m_j) / (m_k + m_j)

    @property
    def extra(self) -> int:
        """Guard digits: those lost to ``1 - z = c^2`` near 0 in the 2F1 (cf. Eq. (main))."""
        cs = [self.projectile_factor(k, j) ** 2 for k in range(self.K) for j in range(self.K)]
        small = [c for c in cs if c != 0]
        lost = max((-math.log10(c) for c in small), default=0.0)
        return 5 + max(0, math.ceil(lost))

    # -- mpmath ----------------------------------------------------------------
    def _constants(self) -> tuple:
        """Rates ``nu_kj``, ``z_kj = 1 - c_kj^2`` and ``Gamma((d+lam)/2)/Gamma((lam+1)/2)``."""
        prec = mpmath.mp.prec
        if prec not in self._cache:
            K, P = self.K, self.params
            half = Fraction(1, 2)
            d1 = to_mpf(P.d - 1)
            nu = [
                [to_mpf(self.fractions[j]) * to_mpf(half * (self.radii[k] + self.radii[j])) ** d1
                 for j in range(K)]
                for k in range(K)
            ]  # fmt: skip
            z = [[to_mpf(1 - self.projectile_factor(k, j) ** 2) for j in range(K)]
                 for k in range(K)]  # fmt: skip
            gcb = mpmath.gammaprod([to_mpf((P.d + P.lam) / 2)], [to_mpf((P.lam + 1) / 2)])
            self._cache[prec] = (nu, z, gcb)
        return self._cache[prec]

    def _beta_mean(self, s, k: int, j: int, z):
        """``<mu^(lam/2) beta_kj^s>/<mu^(lam/2)>``: Eq. (main)'s 2F1 with ``1 - p^2 -> 1 - c^2``."""
        if self.d == 1:  # mu = 1: beta = |c|
            c = abs(self.projectile_factor(k, j))
            return mpmath.mpf(0) if c == 0 else to_mpf(c) ** s
        b, c = to_mpf((self.lam + 1) / 2), to_mpf((self.d + self.lam) / 2)
        if z == 1:  # c_kj = 0: Gauss's sum, convergent since c - b + s/2 = (d - 1 + s)/2 > 0
            return mpmath.gammaprod([c, c - b + s / 2], [c + s / 2, c - b])
        return mpmath.hyp2f1(-s / 2, b, c, z)  # Eq. (main)

    def transfer_matrix_mp(self, s) -> mpmath.matrix:
        """``T_kj(s)``: expected ``sum (child speed/v)^s`` over species-``j`` children of one event.

        At the current mpmath precision.  ``T_kk`` collects the projectile
        continuing (``beta_kl``, any target ``l``) and a struck target of its own
        species (``alpha_kk``); ``T_kj`` the struck targets of species ``j``.

        Examples
        --------
        >>> import mpmath
        >>> T = SpeciesMixture(1, 0, 0, [1, 1], ["0.5", "0.5"]).transfer_matrix_mp(1)
        >>> print(mpmath.nstr(sum(T[0, j] for j in range(2)), 12))  # 1D, r = 0, s = 1: q + p
        1.0
        """
        s = mpmath.mpf(s)
        nu, z, gcb = self._constants()
        K = self.K
        if self.d == 1:
            gamma_ratio = mpmath.mpf(1)
        else:  # <mu^((lam+s)/2)>/<mu^(lam/2)>, Eq. (main)
            lam, d = to_mpf(self.lam), to_mpf(self.d)
            gamma_ratio = mpmath.gammaprod([(s + lam + 1) / 2], [(s + lam + d) / 2]) * gcb
        T = mpmath.matrix(K, K)
        for k in range(K):
            rate = mpmath.fsum(nu[k])
            for j in range(K):
                alpha_mean = to_mpf(self.target_factor(k, j)) ** s * gamma_ratio
                T[k, j] += nu[k][j] * alpha_mean / rate
                T[k, k] += nu[k][j] * self._beta_mean(s, k, j, z[k][j]) / rate
        return T

    def tail_matrix_mp(self, s) -> mpmath.matrix:
        """``M(s)`` of the tail equations, ``M(s) A = 0`` (module docstring), over ``<mu^(lam/2)>``.

        ``M = (T^T - 1) R`` with ``R = diag(sum_j nu_kj)``.

        Examples
        --------
        >>> import mpmath
        >>> M = SpeciesMixture(3, 1, 0, [1], [1]).tail_matrix_mp(mpmath.mpf(2))
        >>> M[0, 0] < 0  # one species: M = G(s) of Eq. (root), negative at s = 2
        True
        """
        T = self.transfer_matrix_mp(s)
        nu, _, _ = self._constants()
        K = self.K
        M = mpmath.matrix(K, K)
        for k in range(K):
            for j in range(K):
                M[k, j] = (T[j, k] - (1 if j == k else 0)) * mpmath.fsum(nu[j])
        return M

    def perron_mp(self, s) -> tuple[mpmath.mpf, list]:
        """Perron root ``rho(T(s))`` and the positive Perron vector of ``T(s)^T`` (sum 1)."""
        T = self.transfer_matrix_mp(s)
        if self.K == 1:
            return T[0, 0], [mpmath.mpf(1)]
        if self.K == 2:  # closed form, no cancellation: both terms under the root are > 0
            t11, t22, t12, t21 = T[0, 0], T[1, 1], T[0, 1], T[1, 0]
            rho = (t11 + t22) / 2 + mpmath.sqrt(((t11 - t22) / 2) ** 2 + t12 * t21)
            y = [t21, rho - t11]  # (T^T - rho) y = 0
        else:
            E, ER = mpmath.eig(T.T)
            i = max(range(self.K), key=lambda n: mpmath.re(E[n]))
            rho = mpmath.re(E[i])
            y = [mpmath.re(ER[n, i]) for n in range(self.K)]
        total = mpmath.fsum(y)
        return rho, [v / total for v in y]

    def root_function_quad(self, s, dps: int = 30) -> mpmath.mpf:
        """``G(s) = rho(T(s)) - 1``: strictly decreasing through 0 at ``s = sigma - d - lam``.

        Closed forms (no quadrature), evaluated in Arb ball arithmetic
        (:meth:`perron_arb`) at ``dps`` digits plus :attr:`extra`, the
        precision doubled while the ball is wider than ``10^-(dps+2)``; the
        midpoint is returned at ``dps`` digits.  The mpmath evaluation
        (:meth:`perron_mp`) is its independent check in the tests.  For one
        species or equal masses ``G`` is Eq. (root) itself.

        Examples
        --------
        >>> from cascade_theory import root_function
        >>> g = SpeciesMixture(2, 1, "0.5", [3, 3], ["0.2", "0.8"]).root_function_quad("1.3", 20)
        >>> abs(g - root_function("4.3", 2, 1, "0.5", digits=20)) < 1e-18
        True
        """
        with mpmath.workdps(dps + 5):
            s = mpmath.mpf(s)
        work = dps + self.extra
        for _ in range(4):
            with arb_workdps(work):
                g = self.perron_arb(to_arb(s)) - 1
                if g.rad() < flint.arb(10) ** (-dps - 2):
                    with mpmath.workdps(dps):
                        return +mpmath.mpf(g.mid())
            work *= 2
        raise VerificationError(f"root_function_quad: G({s}) not resolved for {self!r}: {g}")

    def amplitudes(self, sigma: object, dps: int = 30) -> list:
        """Tail amplitudes ``A_k`` of ``n_k ~ A_k v^-sigma``, normalised to sum 1.

        ``A ~ R^-1 y``, with ``y`` the Perron vector of ``T(s)^T`` at
        ``s = sigma - d - lam`` (the null vector of ``M(s)``).

        Examples
        --------
        >>> A = SpeciesMixture(3, 1, 0, [1, 1], ["0.25", "0.75"]).amplitudes(5.2, 15)
        >>> [round(float(a), 12) for a in A]  # equal masses: A_k = x_k
        [0.25, 0.75]
        """
        with mpmath.workdps(dps + self.extra):
            s = mpmath.mpf(sigma) - to_mpf(self.d + self.lam)
            _, y = self.perron_mp(s)
            nu, _, _ = self._constants()
            A = [y[k] / mpmath.fsum(nu[k]) for k in range(self.K)]
            total = mpmath.fsum(A)
            A = [a / total for a in A]
        return [+a for a in A]

    # -- the CollisionModel interface -------------------------------------------
    def event_average_mp(self, fn: Callable) -> mpmath.mpf:
        """``sum_kj x_k nu_kj <mu^(lam/2) fn(alpha_kj, beta_kj)>`` over Eq. (g) by quadrature.

        All collision events at unit speed with the projectile species drawn by
        number fraction.  For unequal masses this average of Eq. (root) is *not*
        the exponent condition (that is :meth:`root_function_quad`).

        Examples
        --------
        >>> import mpmath
        >>> m = SpeciesMixture(3, 1, 0, [1, 4], ["0.5", "0.5"])
        >>> print(mpmath.nstr(m.event_average_mp(lambda a, b: 1), 12))  # <|cos|> in 3D
        0.5
        """
        nu, _, _ = self._constants()
        total = mpmath.mpf(0)
        for k in range(self.K):
            for j in range(self.K):
                a = to_mpf(self.target_factor(k, j))
                q2 = to_mpf(self.projectile_factor(k, j)) ** 2

                def event(mu, a=a, q2=q2):  # fn of the stretches, beta without cancellation
                    return fn(a * mpmath.sqrt(mu), mpmath.sqrt((1 - mu) + q2 * mu))

                # Eq. (lbe): the rate weight mu^(lam/2) is the average's power
                average = impact_average_mp(event, self.d, to_mpf(self.lam) / 2)
                total += to_mpf(self.fractions[k]) * nu[k][j] * average
        return total

    def sample_events(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
        """``n`` events in proportion to their rate: arrays ``(k, j, alpha, beta)``."""
        K = self.K
        x = np.array([float(f) for f in self.fractions])
        R = np.array([float(v) for v in self.radii])
        nu = x[None, :] * ((R[:, None] + R[None, :]) / 2) ** (float(self.d) - 1)
        weight = (x[:, None] * nu).ravel()
        pair = rng.choice(K * K, size=n, p=weight / weight.sum())
        k, j = pair // K, pair % K
        a, c = self._factor_arrays()
        mu = _sample_mu(rng, n, float(self.d), float(self.lam))
        return k, j, a[k, j] * np.sqrt(mu), np.sqrt(1 - (1 - c[k, j] ** 2) * mu)

    def sample_stretches(self, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` events (pairs by rate, then ``mu``): arrays ``(alpha, beta)``.

        Examples
        --------
        >>> m = SpeciesMixture(1, 0, 0, [1, 1], ["0.5", "0.5"])
        >>> a, b = m.sample_stretches(np.random.default_rng(0), 3)
        >>> (a + b).tolist()  # 1D equal masses: alpha + beta = q + p = 1
        [1.0, 1.0, 1.0]
        """
        _, _, a, b = self.sample_events(rng, n)
        return a, b

    def _factor_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        K = self.K
        a = np.array([[float(self.target_factor(k, j)) for j in range(K)] for k in range(K)])
        c = np.array([[float(self.projectile_factor(k, j)) for j in range(K)] for k in range(K)])
        return a, c

    def mean_rate(self) -> float:
        """``sum_kj x_k nu_kj <mu^(lam/2)>``: the event rate at unit speed, all species."""
        x = [float(f) for f in self.fractions]
        R = [float(v) for v in self.radii]
        e = float(self.d) - 1
        total = sum(
            x[k] * x[j] * ((R[k] + R[j]) / 2) ** e for k in range(self.K) for j in range(self.K)
        )
        return total * mean_rate_weight(float(self.lam), float(self.d))

    def as_dict(self) -> dict:
        """Model name, ``d``, ``lam``, ``r`` and the species lists (exact, as strings)."""
        return {
            "model": self.name,
            "d": str(self.d),
            "lam": str(self.lam),
            "r": str(self.r),
            "masses": [str(m) for m in self.masses],
            "fractions": [str(x) for x in self.fractions],
            "radii": [str(v) for v in self.radii],
        }

    # -- capabilities -----------------------------------------------------------
    @property
    def engines(self) -> frozenset[str]:  # type: ignore[override]
        """The mixture cascade; the gas for integer ``d``."""
        return frozenset({"cascade", "gas"} if gas_runs(self.d, self.lam) else {"cascade"})

    @property
    def species_count(self) -> int:  # type: ignore[override]
        """``K``."""
        return self.K

    def options(self) -> dict[str, str]:
        """``d``, ``lam``, ``r`` and the species lists (exact, comma-separated)."""
        show = lambda xs: ",".join(str(x) for x in xs)  # noqa: E731
        return {
            "d": str(self.d),
            "lam": str(self.lam),
            "r": str(self.r),
            "masses": show(self.masses),
            "fractions": show(self.fractions),
            "radii": show(self.radii),
        }

    def paper_reduction(self) -> CollisionModel | None:
        """The paper's model when every species has the same mass (any radii, any fractions).

        Then ``a_kj = (1 + r)/2 = q`` and ``c_kj = (1 - r)/2 = p`` for every pair, so
        ``T = b I + a P`` with ``P`` stochastic and ``G`` is Eq. (root) itself (module
        docstring); the radii change the rates, not the exponent.
        """
        from .paper import PaperModel

        if len(set(self.masses)) == 1:
            return PaperModel(self.params)
        return None

    def gas_view(self) -> dict:
        """Masses, number fractions and radii (double precision), one fixed ``r``."""
        return gas_view(
            p=float(self.params.p),
            masses=tuple(float(m) for m in self.masses),
            fractions=tuple(float(x) for x in self.fractions),
            radii=tuple(float(v) for v in self.radii),
        )

    def cascade_tables(self, s0: float) -> tuple[np.ndarray, ...]:
        """The mixture cascade's tables at the balancing exponent ``s0``."""
        return _cascade_tables(self, s0)

    # -- Arb --------------------------------------------------------------------
    def _constants_arb(self) -> tuple:
        """``nu_kj`` and the ``2F1`` parameters as Arb balls at the current precision."""
        key = -flint.ctx.prec
        if key not in self._cache:
            K, d, lam = self.K, self.d, self.lam
            half, e = Fraction(1, 2), to_arb(d - 1)
            nu = [
                [to_arb(self.fractions[j]) * (to_arb(half * (self.radii[k] + self.radii[j])).log()
                 * e).exp() for j in range(K)]
                for k in range(K)
            ]  # fmt: skip
            b, c = to_arb((lam + 1) / 2), to_arb((d + lam) / 2)
            self._cache[key] = (nu, b, c, c.gamma() * b.rgamma())
        return self._cache[key]

    def transfer_matrix_arb(self, s: flint.arb) -> list[list[flint.arb]]:
        """``T(s)`` as Arb balls (python-flint), the same closed forms as the mpmath path.

        Examples
        --------
        >>> import flint
        >>> T = SpeciesMixture(1, 0, 0, [1, 1], ["0.5", "0.5"]).transfer_matrix_arb(flint.arb(1))
        >>> (T[0][0] + T[0][1]).contains(1)  # 1D, r = 0, s = 1: q + p = 1
        True
        """
        K = self.K
        nu, b, c, gcb = self._constants_arb()
        ratio = flint.arb(1)
        if self.d != 1:  # <mu^((lam+s)/2)>/<mu^(lam/2)>, Eq. (main)
            ratio = ((s + 2 * b) / 2).gamma() * ((s + 2 * c) / 2).rgamma() * gcb
        T = [[flint.arb(0) for _ in range(K)] for _ in range(K)]
        betas: dict[Fraction, flint.arb] = {}
        for k in range(K):
            rate = sum(nu[k], flint.arb(0))
            for j in range(K):
                cc = self.projectile_factor(k, j)
                if cc * cc not in betas:
                    betas[cc * cc] = self._beta_mean_arb(s, abs(cc), b, c)
                alpha = (to_arb(self.target_factor(k, j)).log() * s).exp() * ratio
                T[k][j] += nu[k][j] * alpha / rate
                T[k][k] += nu[k][j] * betas[cc * cc] / rate
        return T

    def _beta_mean_arb(self, s: flint.arb, cc: Fraction, b: flint.arb, c: flint.arb):
        """``<mu^(lam/2) beta^s>/<mu^(lam/2)>`` in Arb, ``cc = |c_kj|``."""
        if self.d == 1:
            return flint.arb(0) if cc == 0 else (to_arb(cc).log() * s).exp()
        if cc == 0:  # Gauss's sum
            top = c.gamma() * (c - b + s / 2).gamma()
            return top * (c + s / 2).rgamma() * (c - b).rgamma()
        return hyp2f1_arb(-s / 2, b, c, to_arb(1 - cc * cc))  # Eq. (main)'s 2F1, at 1 - c^2

    def perron_arb(self, s: flint.arb) -> flint.arb:
        """The Perron root ``rho(T(s))`` as an Arb ball (closed form for ``K <= 2``).

        For ``K >= 3`` Arb's eigenvalues (``acb_mat.eig``), and where those cannot
        be isolated (equal species give a repeated eigenvalue below the Perron
        root, which is always simple) the Collatz-Wielandt bounds of
        :func:`perron_root_bounds_arb`, proved for the positive ``T(s)``.

        Examples
        --------
        >>> m = SpeciesMixture(2, 0, "0.1", [3, 3, 3], ["0.25", "0.25", "0.5"])
        >>> rho = m.perron_arb(flint.arb("1.2"))  # repeated eigenvalues: Collatz-Wielandt
        >>> bool(rho.rad() < 1e-12)
        True
        """
        T = self.transfer_matrix_arb(s)
        if self.K == 1:
            return T[0][0]
        if self.K == 2:
            t11, t22, t12, t21 = T[0][0], T[1][1], T[0][1], T[1][0]
            half_gap = (t11 - t22) / 2  # squared by a product: arb ** 2 of a ball at 0 is nan
            return (t11 + t22) / 2 + (half_gap * half_gap + t12 * t21).sqrt()
        try:
            eig = flint.acb_mat(flint.arb_mat(T)).eig()
        except ValueError:  # "failed to isolate eigenvalues": repeated or clustered ones
            return perron_root_bounds_arb(T)
        best = max(eig, key=lambda z: float(z.real.mid()))
        return best.real

    def closed_form(self) -> None:
        """None: the root function is the Perron root ``rho(T(s)) - 1``, not Eq. (main) itself.

        (Equal masses reduce it to Eq. (main), module docstring; the Perron path is
        kept for them too, and must agree with the paper's to every digit.)
        """
        return None

    def root_function_arb(self, s: flint.arb) -> flint.arb:
        """``G(s) = rho(T(s)) - 1`` as an Arb ball: the certification path's root function.

        Examples
        --------
        >>> m = SpeciesMixture(1, 0, 0, [1, 1], ["0.5", "0.5"])
        >>> m.root_function_arb(flint.arb(1)).contains(0)  # 1D, equal masses: p + q - 1 = 0
        True
        """
        return self.perron_arb(s) - 1

    def cost_hint(self) -> CostHint:
        """The Perron root of the ``K x K`` transfer matrix: ``K^2`` entries of 2F1s each.

        Examples
        --------
        >>> SpeciesMixture(3, 1, 0, [1, 10], ["0.5", "0.5"]).cost_hint()
        CostHint(path='species', size=4)
        """
        return CostHint("species", self.K * self.K)


def perron_root_bounds_arb(T: Sequence[Sequence[flint.arb]]) -> flint.arb:
    """The Perron root of a positive square matrix as an Arb ball, by Collatz-Wielandt bounds.

    For a nonnegative irreducible matrix ``A`` and any positive vector ``x``,
    ``min_i (A x)_i / x_i <= rho(A) <= max_i (A x)_i / x_i``.  ``x`` is the
    Perron vector computed by mpmath from the midpoints at the current
    python-flint precision (any positive ``x`` gives valid bounds; an accurate one
    gives tight bounds), and the quotients are evaluated in Arb on the balls of
    ``A``: the ball returned is proved to contain ``rho(A)``.  Nothing assumes the
    other eigenvalues are distinct.

    Raises
    ------
    VerificationError
        A matrix entry is not proved positive (irreducibility is then not
        established), or the computed vector is not positive.

    Examples
    --------
    >>> A = [[flint.arb(2), flint.arb(1)], [flint.arb(1), flint.arb(2)]]  # rho = 3
    >>> perron_root_bounds_arb(A).contains(3)
    True
    """
    K = len(T)
    if not all(T[k][j] > 0 for k in range(K) for j in range(K)):
        raise VerificationError("perron_root_bounds_arb: the matrix is not proved positive")
    with mpmath.workprec(flint.ctx.prec + 10):
        A = mpmath.matrix([[arb_to_mpf(T[k][j]) for j in range(K)] for k in range(K)])
        E, ER = mpmath.eig(A)
        i = max(range(K), key=lambda n: mpmath.re(E[n]))
        x = [mpmath.re(ER[n, i]) for n in range(K)]
        scale = mpmath.fsum(x)
        x = [v / scale for v in x]
    if not all(v > 0 for v in x):
        raise VerificationError("perron_root_bounds_arb: the Perron vector is not positive")
    xs = [to_arb(v) for v in x]  # exact balls: any positive vector gives valid bounds
    ratios = [sum((T[k][j] * xs[j] for j in range(K)), flint.arb(0)) / xs[k] for k in range(K)]
    low, high = ratios[0].lower(), ratios[0].upper()  # exact points: comparisons decide
    for q in ratios[1:]:
        low = q.lower() if q.lower() < low else low
        high = q.upper() if q.upper() > high else high
    return low.union(high)


def _sample_mu(rng: np.random.Generator, n: int, d: float, lam: float) -> np.ndarray:
    """Impacts of events: Eq. (g) weighted by ``mu^(lam/2)``, a Beta((lam+1)/2, (d-1)/2) law."""
    return np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)


# -- the multi-species cascade's tables (the engine: sim.cascade.mixture_cascade) ---------
def _cascade_tables(model: SpeciesMixture, s0: float) -> tuple[np.ndarray, ...]:
    """Target-choice probabilities (cumulative), ``a``, ``c``, rates, Perron vector of ``T(s0)``."""
    x = np.array([float(f) for f in model.fractions])
    R = np.array([float(v) for v in model.radii])
    nu = x[None, :] * ((R[:, None] + R[None, :]) / 2) ** (float(model.d) - 1)
    rate = nu.sum(axis=1) * mean_rate_weight(float(model.lam), float(model.d))
    cum = np.cumsum(nu / nu.sum(axis=1, keepdims=True), axis=1)
    a, c = model._factor_arrays()
    with mpmath.workdps(15):
        T = model.transfer_matrix_mp(mpmath.mpf(s0))
    vals, vecs = np.linalg.eig(np.array(T.tolist(), dtype=float))
    h = np.abs(vecs[:, int(np.argmax(vals.real))].real)  # T(s0) h = rho h, h > 0
    return cum, a, c, rate, h / h.max()
