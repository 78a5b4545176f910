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
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import mpmath
import numpy as np

from ..params import ParameterError, Params, exact
from ..precision import VerificationError, arb_workdps, decimal_nearest, to_arb, to_mpf
from .averages import mean_rate_weight
from .impact import impact_average_mp
from .model import CostHint, ParamsModel

__all__ = [
    "MixtureCascade",
    "SpeciesEnclosure",
    "SpeciesMixture",
    "binary_mixture_table",
    "mixture_cascade",
    "render_binary_table",
    "sigma_species_certified",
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
        As for :class:`~cascade_theory.params.Params` (exact; strings are decimals).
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
        return to_arb(1 - cc * cc).hypgeom_2f1(-s / 2, b, c)  # Eq. (main)

    def perron_arb(self, s: flint.arb) -> flint.arb:
        """The Perron root ``rho(T(s))`` as an Arb ball (closed form for ``K <= 2``)."""
        T = self.transfer_matrix_arb(s)
        if self.K == 1:
            return T[0][0]
        if self.K == 2:
            t11, t22, t12, t21 = T[0][0], T[1][1], T[0][1], T[1][0]
            half_gap = (t11 - t22) / 2  # squared by a product: arb ** 2 of a ball at 0 is nan
            return (t11 + t22) / 2 + (half_gap * half_gap + t12 * t21).sqrt()
        eig = flint.acb_mat(flint.arb_mat(T)).eig()
        best = max(eig, key=lambda z: float(z.real.mid()))
        return best.real

    def cost_hint(self) -> CostHint:
        """The Perron root of the ``K x K`` transfer matrix: ``K^2`` entries of 2F1s each.

        Examples
        --------
        >>> SpeciesMixture(3, 1, 0, [1, 10], ["0.5", "0.5"]).cost_hint()
        CostHint(path='species', size=4)
        """
        return CostHint("species", self.K * self.K)


def _sample_mu(rng: np.random.Generator, n: int, d: float, lam: float) -> np.ndarray:
    """Impacts of events: Eq. (g) weighted by ``mu^(lam/2)``, a Beta((lam+1)/2, (d-1)/2) law."""
    return np.ones(n) if d == 1 else rng.beta((lam + 1) / 2, (d - 1) / 2, n)


# -- certified exponent ----------------------------------------------------------
@dataclass(frozen=True)
class SpeciesEnclosure:
    """An interval ``[lower, upper]`` proved to contain sigma of a :class:`SpeciesMixture`.

    Arb ball arithmetic proved ``rho(T(lower - d - lam)) > 1 > rho(T(upper - d - lam))``;
    the root is unique in ``[1, 2]`` (module docstring), so sigma lies between.
    """

    lower: mpmath.mpf
    upper: mpmath.mpf
    digits: int
    method: str

    def rounded(self, digits: int) -> str | None:
        """The ``digits``-digit decimal both endpoints round to (half to even), or None."""
        low = decimal_nearest(self.lower, digits)
        return low if low == decimal_nearest(self.upper, digits) else None


def _enclose(model: SpeciesMixture, digits: int) -> SpeciesEnclosure:
    """Arb sign change of ``rho(T(s)) - 1`` around the verified mpmath root."""
    from ..exponent import sigma  # lazy: the solver imports the collision package

    center = sigma(model, digits=digits + 4)
    shift = model.d + model.lam
    with mpmath.workdps(digits + 8):
        half = center * mpmath.mpf(10) ** (-digits) * mpmath.mpf("0.45")
        lower, upper = center - half, center + half
    dps = digits + 10 + model.extra
    for _ in range(5):
        with arb_workdps(dps):
            g_lo = model.perron_arb(to_arb(lower) - to_arb(shift)) - 1
            g_hi = model.perron_arb(to_arb(upper) - to_arb(shift)) - 1
            if g_lo > 0 and g_hi < 0:
                method = f"Arb sign change of rho(T(s)) - 1 at {flint.ctx.prec} bits"
                return SpeciesEnclosure(lower, upper, digits, method)
            if g_lo < 0 or g_hi > 0:
                raise VerificationError(f"sigma_species_certified: no sign change for {model!r}")
        dps *= 2
    raise VerificationError(f"sigma_species_certified: signs undecided for {model!r}")


def sigma_species_certified(
    model: SpeciesMixture, digits: int = 20
) -> tuple[str, SpeciesEnclosure]:
    """The exponent sigma of a mixture correctly rounded to ``digits`` digits, Arb-proved.

    Ziv's strategy as in :func:`~cascade_theory.sigma_certified_digits`:
    enclosures at ``digits + 2``, then more, until both ends round alike.

    Examples
    --------
    >>> text, enc = sigma_species_certified(SpeciesMixture(2, 0, 0, [1], [1]), digits=15)
    >>> text  # one species: the 2D Maxwell value of Eq. (main), 3.19520 in Sec. V
    '3.19520213301578'
    """
    extra = 2
    while True:
        enc = _enclose(model, digits + extra)
        text = enc.rounded(digits)
        if text is not None:
            return text, enc
        if extra >= 200:
            raise VerificationError(f"sigma_species_certified: {enc} straddles a boundary")
        extra = 10 if extra == 2 else 2 * extra


# -- multi-species cascade Monte Carlo ------------------------------------------
@dataclass
class MixtureCascade:
    """Per-batch, per-species speed histograms of the weighted multi-species cascade."""

    edges: np.ndarray
    counts: np.ndarray  # shape (batches, K, bins)
    events: int
    window: tuple[float, float]
    fits: dict = field(default_factory=dict)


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


def _cascade_batch(model, rng, n, edges, v_min, s0, tables) -> tuple[np.ndarray, int]:
    """Lines from speed 1 (species by fraction) down to ``v_min``; dwell-weighted histograms."""
    cum, a, c, rate, h = tables
    K, nb = model.K, len(edges) - 1
    d, lam = float(model.d), float(model.lam)
    counts = np.zeros((K, nb))
    sp = rng.choice(K, size=n, p=[float(f) for f in model.fractions])
    v, w = np.ones(n), np.ones(n)
    events = 0
    for _ in range(1_000_000):
        if v.size == 0:
            break
        idx = np.searchsorted(edges, v, side="right") - 1
        ok = (idx >= 0) & (idx < nb)
        np.add.at(counts, (sp[ok], idx[ok]), (w / (rate[sp] * v**lam))[ok])  # expected dwell
        j = (rng.random(v.size)[:, None] > cum[sp]).sum(axis=1)  # target species, by nu_kj
        j = np.minimum(j, K - 1)
        mu = _sample_mu(rng, v.size, d, lam)
        alpha = a[sp, j] * np.sqrt(mu)  # the struck target (species j)
        beta = np.sqrt(np.maximum(1 - (1 - c[sp, j] ** 2) * mu, 0))  # the projectile (species k)
        ta, tb = alpha**s0 * h[j], beta**s0 * h[sp]
        pa = ta / (ta + tb)
        take = rng.random(v.size) < pa
        v = np.where(take, alpha, beta) * v  # Eq. (cp), one child followed
        w = w / np.where(take, pa, 1 - pa)
        sp = np.where(take, j, sp)
        events += v.size
        alive = v >= v_min
        v, w, sp = v[alive], w[alive], sp[alive]
    return counts, events


def mixture_cascade(
    model: SpeciesMixture,
    lines: int = 20000,
    batches: int = 10,
    *,
    seed: int = 0,
    v_min: float = 1e-7,
    window: tuple[float, float] = (1e-5, 1e-2),
    s0: float = 1.5,
) -> MixtureCascade:
    """The linear tail process of the mixture, followed one weighted line per source particle.

    As :mod:`cascade_theory.sim.cascade` for one species: at each event the line
    continues as the struck target (``alpha``, species ``j``) with probability
    ``alpha^s0 h_j/(alpha^s0 h_j + beta^s0 h_k)``, else as the projectile
    (``beta``, species ``k``), its weight divided by that probability, so the
    expected weighted occupation is that of the full branching process whatever
    the choice.  ``h`` is the Perron vector of ``T(s0)`` at the fixed
    ``s0 = 3/2`` (not the answer): it balances the weights across species, as
    ``s0`` balances them across speeds.  Lines can move *up*
    (``alpha > 1`` for a heavy projectile), but never by more than
    ``(1 + r)^(K-1)`` overall (module docstring), so a line stopped below
    ``v_min`` could not have come back above ``2^(K-1) v_min``: the sink
    disturbs nothing in a window above that.
    The fit (sim.observe's batch estimator) is made on the total and on each
    species: ``fits["total"]``, ``fits[k]``.

    Examples
    --------
    >>> res = mixture_cascade(SpeciesMixture(3, 1, 0, [1, 2], ["0.5", "0.5"]), 2000, 4,
    ...                       v_min=1e-5, window=(1e-4, 1e-2))
    >>> 5.0 < res.fits["total"]["sigma_estimate"] < 5.5
    True
    """
    from ..sim.observe import batch_tail_exponent, log_edges  # lazy: sims sit downstream

    edges = log_edges(v_min, 10.0, per_decade=10)
    rng = np.random.default_rng(seed)
    tables = _cascade_tables(model, s0)
    runs = [
        _cascade_batch(model, rng, max(1, lines // batches), edges, v_min, s0, tables)
        for _ in range(batches)
    ]
    counts = np.array([c for c, _ in runs])
    out = MixtureCascade(edges, counts, sum(e for _, e in runs), window)
    d = float(model.d)
    out.fits["total"] = batch_tail_exponent(counts.sum(axis=1), edges, d, window)
    for k in range(model.K):
        out.fits[k] = batch_tail_exponent(counts[:, k, :], edges, d, window)
    return out


# -- the binary-mixture table ----------------------------------------------------
@dataclass(frozen=True)
class BinaryRow:
    """One cell: ``(d, lam, r)``, mass ratio ``m2/m1``, fraction ``x1`` of species 1, sigma."""

    d: Fraction
    lam: Fraction
    r: Fraction
    mass_ratio: Fraction
    x1: Fraction
    sigma: str
    lower: str
    upper: str


def binary_mixture_table(
    ds: Sequence[object] = (2, 3),
    lams: Sequence[object] = (0, 1),
    rs: Sequence[object] = (0, "0.5"),
    mass_ratios: Sequence[object] = (1, 2, 5, 10, 100),
    x1s: Sequence[object] = ("0.1", "0.5", "0.9"),
    digits: int = 20,
) -> list[BinaryRow]:
    """Certified sigma of binary mixtures (equal radii) over ``(d, lam, r, m2/m1, x1)``.

    Each value is correctly rounded to ``digits`` digits, proved by
    :func:`sigma_species_certified`.  Species 1 has mass 1 and fraction ``x1``.

    Examples
    --------
    >>> rows = binary_mixture_table([3], [1], ["0.5"], [10], ["0.5"], digits=12)
    >>> rows[0].sigma
    '5.42807472263'
    """
    rows = []
    for d in ds:
        for lam in lams:
            for r in rs:
                for ratio in mass_ratios:
                    for x1 in x1s:
                        x = exact(x1, "x1")
                        model = SpeciesMixture(d, lam, r, [1, ratio], [x, 1 - x])
                        text, enc = sigma_species_certified(model, digits)
                        n = digits + 4
                        lo, hi = (decimal_nearest(e, n) for e in (enc.lower, enc.upper))
                        P = model.params
                        rows.append(BinaryRow(P.d, P.lam, P.r, exact(ratio, "m"), x, text, lo, hi))
    return rows


def _dec(x: Fraction) -> str:
    """An exact number as the shortest decimal (the grid values are short decimals)."""
    if x.denominator == 1:
        return str(x.numerator)
    text = format(float(x), ".15g")
    return text if Fraction(text) == x else str(x)


def render_binary_table(rows: Sequence[BinaryRow], fmt: str, digits: int) -> str:
    """Render the rows of :func:`binary_mixture_table` as ``md``, ``csv`` or ``tex``.

    Examples
    --------
    >>> rows = binary_mixture_table([3], [1], ["0.5"], [10], ["0.5"], digits=12)
    >>> print(render_binary_table(rows, "csv", 12).splitlines()[-1])
    3,1,0.5,10,0.5,5.42807472263,5.428074722632870,5.428074722632919
    """
    what = (
        f"sigma of binary mixtures (species 1: mass 1, fraction x1; species 2: mass m2/m1; "
        f"equal radii), digits proved by an Arb enclosure of the root of rho(T(s)) = 1, "
        f"{digits} significant digits"
    )
    cells = [
        [_dec(r.d), _dec(r.lam), _dec(r.r), _dec(r.mass_ratio), _dec(r.x1), r.sigma] for r in rows
    ]
    if fmt == "csv":
        lines = [f"# {what}", "d,lam,r,m2/m1,x1,sigma,lower,upper"]
        lines += [",".join([*c, r.lower, r.upper]) for c, r in zip(cells, rows, strict=True)]
    elif fmt == "md":
        lines = [f"<!-- {what} -->", "", f"**Tail exponent of binary mixtures, certified, "
                 f"{digits} significant digits.**", "",
                 "| d | lam | r | m2/m1 | x1 | sigma |",
                 "|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
        lines += ["| " + " | ".join(c) + " |" for c in cells]
    elif fmt == "tex":
        lines = [f"% {what}", r"\begin{table}", r"\centering",
                 r"\caption{Tail exponent $\sigma$ of binary mixtures, certified.}",
                 r"\label{tab:sigma-binary-mixtures}", r"\begin{tabular}{rrrrrl}", r"\toprule",
                 r"$d$ & $\lambda$ & $r$ & $m_2/m_1$ & $x_1$ & $\sigma$ \\",
                 r"\midrule"]  # fmt: skip
        lines += [" & ".join(c) + r" \\" for c in cells]
        lines += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
    else:
        raise ParameterError("fmt", fmt, "one of 'md', 'csv', 'tex'")
    return "\n".join(lines) + "\n"
