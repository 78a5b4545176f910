"""The freely cooling cut-off in any dimension: the scaling function phi_d and its asymptotics.

Derivation (checked with sympy in ``tests/cooling/test_cutoff_d.py``).  Eq. (lbe) with
``f(v, t) = v^-sigma phi(v/V(t))``, ``sigma`` the stationary root (Eq. (root)),
``s = sigma - d - lam``, ``x = v/V`` and Haff's law ``V'/V = -c V^lam``
(Eq. (Vhaff)) gives

    c phi'(x) = x^(lam-1) < mu^(lam/2) [alpha^s phi(x/alpha) + beta^s phi(x/beta) - phi(x)] >,

Eq. (scaling-eq) in one dimension.  With ``y = x^lam``, ``psi(y) = phi(x)``,
the event average ``E[.] = <mu^(lam/2) .> / <mu^(lam/2)>`` and
``kappa = lam c / <mu^(lam/2)>``:

    kappa psi'(y) = E[alpha^s psi(y alpha^-lam) + beta^s psi(y beta^-lam)] - psi(y),

an advanced equation (every argument is ``>= y``) with ``psi(0) = 1``,
``psi(oo) = 0``.  Constants solve it (``E[alpha^s + beta^s] = 1`` is
Eq. (root)), so ``omega = 1 - psi`` solves it too.

Normalisation.  ``V -> k V`` maps ``kappa -> kappa k^-lam``; we fix
``kappa = 2^-lam``, that is ``c = 2^-lam <mu^(lam/2)> / lam``, so that the
leading large-x decay is ``exp[-(2x)^lam]`` in every dimension, the first
term of Eq. (phix-g).  At ``d = 1``, ``r = 0`` this is the paper's
``c = 2^-lam / lam`` and :func:`cascade_theory.cooling.cutoff.phi` is reproduced.

Asymptotics (derived in docs/cooling.md, measured by :func:`measure_asymptotics`).
With ``K = 1/kappa = 2^lam`` and ``psi = e^(-K y) chi``,

    chi'(y) = K E[alpha^s e^(-K y (alpha^-lam - 1)) chi(y alpha^-lam)
                 + beta^s e^(-K y (beta^-lam - 1)) chi(y beta^-lam)].

Grazing impacts (``mu -> 0``, ``beta -> 1``) keep the beta term of order
``y^-nu``, ``nu = (lam+1)/2``: ``(ln chi)' ~ a y^-nu`` with
``a = K Gamma(nu) (K lam (1 - p^2)/2)^-nu / B(nu, (d-1)/2)``, so that for
``d > 1``

    phi_d(x) ~ D x^a e^(-2x)                                  (lam = 1),
    phi_d(x) ~ D exp[-(2x)^lam + a x^(lam (1-lam)/2) / (1 - nu)]   (lam < 1),

and not the pure exponential of 1D.  At small ``x`` grazing impacts again
decide: a particle near ``V`` can drop to ``alpha v``, ``alpha`` as small as
one likes, in one collision, so the deficit ``1 - phi`` is a power law,

    1 - phi_d(x) ~ C x^(s + 1 + 2 lam)        (d > 1),

not the log-normal ``exp[-A (ln 1/x)^2]`` of 1D.

Numerics (double precision).  Chebyshev collocation in ``u = ln y`` on panels
of width 1/2 (finer around the drop of psi, ``K dy <= 6``): the panels below
``y_cut`` (3/4 of ``int psi dy``, where ``omega ~ 0.1``) carry
``omega = y^rho eta(u)`` with ``rho = (s+1)/lam + 2`` (so that ``1 - phi``
keeps its relative accuracy however small), the others ``psi = e^envelope(y) xi(u)``
with the derived large-y envelope; past ``Y`` the last polynomial continues a
little, then ``xi`` is frozen where the weights are below ``e^-30``.  The angular
average is a composite Gauss-Jacobi / Gauss-Legendre rule on geometrically graded
panels in ``mu``, down to where every alpha gain lands past ``Y``.  The panels
above the drop of psi are refined (widths 1/2, 1/8, 1/16 in turn) until the
``n`` and ``n - 8`` node solutions agree: small ``lam`` with ``r`` near 1 needs
it (the near-elastic head-on alpha gain, docs/cooling.md).  The corner
``lam < 1/4``, ``r >= 9/10`` of ``d > 1`` (``UNVERIFIED_CORNER``) is solved for
``lam >= 1/10``, ``r <= 19/20`` (``CORNER_RESOLVED``) and refused beyond.
Every solution is verified before use: a second resolution, and the residual of
the equation evaluated independently of the solver, by adaptive QUADPACK
quadrature over Eq. (g) on the solution's interpolant (:func:`residual_d`).
A failed check raises VerificationError; the method, its error control and the
verified parameter grid are in docs/cooling.md.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
import warnings
from dataclasses import dataclass
from fractions import Fraction

import mpmath
import numpy as np
from scipy import integrate
from scipy.special import betaln, roots_jacobi

from ..collision import (
    alpha_np,
    beta_np,
    mean_mu_power,
)
from ..core.params import ParameterError, Params, check_digits, exact
from ..core.precision import VerificationError
from ..driven.exponent import root_function, sigma

__all__ = [
    "CORNER_RESOLVED",
    "MAX_DIGITS_D",
    "UNVERIFIED_CORNER",
    "CutoffAsymptotics",
    "CutoffSolution",
    "check_cutoff_d",
    "clear_solutions",
    "event_density",
    "log_slope",
    "measure_asymptotics",
    "one_minus_phi_d",
    "phi_d",
    "residual_d",
    "small_x_power",
    "solve_cutoff_d",
    "tail_power",
    "tail_rate",
    "tail_rate_profile",
]

MAX_DIGITS_D = 10
"""Most significant digits the double-precision solver verifies."""

UNVERIFIED_CORNER = (Fraction(1, 4), Fraction(9, 10))
"""``(lam, r)``: for ``d > 1``, ``lam < 1/4`` with ``r >= 9/10`` is the hard corner (measured)."""

CORNER_RESOLVED = (Fraction(1, 10), Fraction(19, 20))
"""``(lam, r)``: inside the corner, ``lam >= 1/10`` with ``r <= 19/20`` is solved (refined outer
panels) and the rest refused: ``lam < 1/10`` or ``r > 19/20`` (measured failures)."""

RESIDUAL_TOL = 1e-8
"""Largest relative residual accepted at the verification points."""

QUAD_DPS = 20
_T_STEP = 1.0  # spacing of the breakpoints in t = ln mu
"""Working digits of the verifying quadrature (its error estimate is reliable there)."""

_N_PANEL = 28  # Chebyshev nodes per panel (the check solves again with 8 fewer)
_WIDTH = 0.5  # panel width in u = ln y (width 1 resolved the drop of psi to 1e-9 only)
_OUTER_WIDTHS = (0.5, 0.125, 0.0625)  # outer panel widths tried in turn (see _resolved)
_DROP = 6.0  # largest K dy of a panel around the drop of psi (see _edges)
_CUT, _CUT_1D = 0.75, 0.25  # y_cut / int psi dy in d > 1 and in 1D (see _setup)
_MU_FLOOR = 1e-280  # smallest mu of the event rule (double precision)
_Y_MAX_K = 700.0  # K Y: phi ~ e^-700 at the outer end
_REACH = 0.05  # in u: the last panel's polynomial continues this far past Y


# ----------------------------------------------------------------- parameters --
@dataclass(frozen=True)
class _Setup:
    """The numbers of one parameter point in double precision."""

    lam: float
    d: float
    p: float
    s: float  # sigma - d - lam
    kappa: float
    rho: float
    y_min: float
    y_cut: float
    y_max: float
    a: float  # grazing gain: (ln chi)' ~ a y^-nu
    mean: float  # int_0^oo psi dy

    @property
    def K(self) -> float:
        return 1.0 / self.kappa

    @property
    def nu(self) -> float:
        return (self.lam + 1) / 2

    def envelope(self, y):
        """Ln of the factor taken out of psi on the chi panels: -K y + a int_(y_cut)^y t^-nu dt."""
        if self.nu == 1:
            g = self.a * np.log(y / self.y_cut)
        else:
            g = self.a * (y ** (1 - self.nu) - self.y_cut ** (1 - self.nu)) / (1 - self.nu)
        return -self.K * y + g


def _check(lam: object, d: object, r: object) -> Params:
    P = Params(d, lam, r)
    if P.lam == 0:
        raise ParameterError("lam", lam, "0 < lam <= 1", reason="lam = 0 has an algebraic tail")
    if P.d != 1 and P.d not in (2, 3):
        raise ParameterError("d", d, "d = 1, 2 or 3")
    if P.d != 1 and P.lam < UNVERIFIED_CORNER[0] and P.r >= UNVERIFIED_CORNER[1]:
        lam_ok, r_ok = CORNER_RESOLVED
        if P.r > r_ok:
            raise ParameterError(
                "r",
                str(r) if isinstance(r, Fraction) else r,
                "0 <= r <= 19/20 when lam < 1/4 in d = 2, 3",
                reason="the outer panels do not resolve phi_d there: at (lam, r) = "
                "(1/10, 99/100) in 2D the 28- and 20-node solutions differ by 1.3e-6 "
                "on outer panels 1/16 wide (docs/cooling.md)",
            )
        if P.lam < lam_ok:
            raise ParameterError(
                "lam",
                str(lam) if isinstance(lam, Fraction) else lam,
                "1/10 <= lam when r >= 9/10 in d = 2, 3",
                reason="the outer panels do not resolve phi_d there: at (lam, r) = "
                "(1/20, 19/20) in 2D the 28- and 20-node solutions differ by 7.1e-7 "
                "on outer panels 1/16 wide (docs/cooling.md)",
            )
    return P


def _setup(P: Params) -> _Setup:
    lam, d, p = float(P.lam), float(P.d), float(P.p)
    sig = sigma(P, None, None, digits=20)
    s = float(sig) - d - lam  # Eq. (root)
    kappa = 2.0**-lam  # the normalisation of V (module docstring)
    # int_0^oo psi dy = kappa / (1 - E[alpha^(s+lam) + beta^(s+lam)]): the scale of the drop
    mean = kappa / -float(root_function(sig + P.lam, P.d, P.lam, P.r, digits=15))
    # Above y_cut omega is 1 - psi: an error e of psi is an error e / omega(y_cut) of
    # omega, which the continuity row hands to every omega panel.  mean / 4 put omega(y_cut)
    # at 2e-6 for lam = 1/4, r = 0.9 (resolution difference 4e-7); at 3/4 of the mean
    # omega(y_cut) is 0.06 to 0.4 over 0.1 <= lam <= 1, 0 <= r <= 0.95 in d = 2, 3.
    # In 1D omega carries absolute accuracy only and mean / 4 is kept.
    y_cut = mean * (_CUT_1D if d == 1 else _CUT)
    if d == 1:  # log-normal deficit: omega itself on the first panel
        rho, y_min = 0.0, y_cut * math.exp(-20.0 * math.sqrt(lam))
    else:  # y_min (hence x_min) stays tied to mean / 4, not to y_cut
        rho = (s + 1) / lam + 2  # 1 - phi ~ y^rho (docs/cooling.md)
        y_min = mean * _CUT_1D * min(10.0 ** (-30.0 / rho), 1e-3)
    a = tail_rate(lam, d, p)
    return _Setup(lam, d, p, s, kappa, rho, y_min, y_cut, _Y_MAX_K * kappa, a, mean)


def tail_rate(lam: float, d: float, p: float) -> float:
    """``a`` of the grazing gain, ``(ln chi)' ~ a y^-nu`` at large ``y`` (docs/cooling.md).

    ``a = K Gamma(nu) (K lam (1 - p^2)/2)^-nu / B(nu, (d-1)/2)``, ``nu = (lam+1)/2``,
    ``K = 2^lam``; zero in one dimension (no grazing impacts).

    Examples
    --------
    >>> round(tail_rate(1.0, 3.0, 0.5), 12)  # 8/3
    2.666666666667
    """
    if d == 1:
        return 0.0
    K, nu = 2.0**lam, (lam + 1) / 2
    return (
        K * math.gamma(nu) * (K * lam * (1 - p * p) / 2) ** -nu / math.exp(betaln(nu, (d - 1) / 2))
    )


# ------------------------------------------------------------- the quadrature --
def _gauss_panel(lo: float, hi: float, n: int):
    t, w = np.polynomial.legendre.leggauss(n)
    return lo + (hi - lo) * (t + 1) / 2, w * (hi - lo) / 2


def _event_rule(S: _Setup, mu_floor: float, n: int = 10):
    """Nodes and weights of E[.] = <mu^(lam/2) .> / <mu^(lam/2)> over Eq. (g)."""
    if S.d == 1:
        return np.ones(1), np.ones(1)
    b, a = (S.lam - 1) / 2, (S.d - 3) / 2  # exponents of mu and 1 - mu
    log_norm = betaln((S.lam + 1) / 2, (S.d - 1) / 2)  # Eq. (g) times the rate weight
    k_lo = max(1, math.ceil(math.log2(0.5 / mu_floor)))
    edges = 0.5 * 2.0 ** -np.arange(k_lo + 1.0)
    mus, ws = [], []
    t, w = roots_jacobi(n, 0.0, b)  # [0, edges[-1]]: weight mu^b built in
    e = edges[-1]
    mu = e * (t + 1) / 2
    mus.append(mu)
    ws.append(w * (e / 2) ** (b + 1) * (1 - mu) ** a)
    for lo, hi in zip(edges[1:], edges[:-1], strict=True):
        mu, w = _gauss_panel(lo, hi, n)
        mus.append(mu)
        ws.append(w * mu**b * (1 - mu) ** a)
    hi_edges = 1 - 0.5 * 2.0 ** -np.arange(41.0)
    for lo, hi in itertools.pairwise(hi_edges):
        mu, w = _gauss_panel(lo, hi, n)
        mus.append(mu)
        ws.append(w * mu**b * (1 - mu) ** a)
    t, w = roots_jacobi(n, a, 0.0)  # [hi_edges[-1], 1]: weight (1 - mu)^a built in
    e = 1 - hi_edges[-1]
    mu = 1 - e * (1 - t) / 2
    mus.append(mu)
    ws.append(w * (e / 2) ** (a + 1) * mu**b)
    return np.concatenate(mus), np.concatenate(ws) / math.exp(log_norm)


# ------------------------------------------------------- Chebyshev panels ----
@dataclass(frozen=True)
class _Panel:
    lo: float  # in u = ln y
    hi: float
    nodes: np.ndarray  # u
    bary: np.ndarray
    diff: np.ndarray  # d/du
    omega: bool  # True: omega = y^rho eta; False: psi = e^(-K y) chi


def _panel(lo: float, hi: float, n: int, omega: bool) -> _Panel:
    j = np.arange(n)
    t = -np.cos(np.pi * j / (n - 1))  # ascending Lobatto nodes
    w = (-1.0) ** j
    w[0] /= 2
    w[-1] /= 2
    D = np.zeros((n, n))
    for i in range(n):
        for k in range(n):
            if i != k:
                D[i, k] = (w[k] / w[i]) / (t[i] - t[k])
        D[i, i] = -D[i].sum()
    scale = (hi - lo) / 2
    return _Panel(lo, hi, lo + scale * (t + 1), w, D / scale, omega)


def _interp(P: _Panel, u: np.ndarray) -> np.ndarray:
    """Barycentric interpolation matrix (len(u), n) of the panel's nodal values."""
    diff = u[:, None] - P.nodes[None, :]
    exact_hit = diff == 0
    diff[exact_hit] = 1.0
    M = P.bary[None, :] / diff
    M /= M.sum(axis=1, keepdims=True)
    rows = exact_hit.any(axis=1)
    M[rows] = exact_hit[rows].astype(float)
    return M


def _reference_interp(t: np.ndarray, bary: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Barycentric interpolation matrix (len(x), n) on the reference nodes ``t``."""
    diff = x[:, None] - t[None, :]
    exact_hit = diff == 0
    diff[exact_hit] = 1.0
    M = bary[None, :] / diff
    M /= M.sum(axis=1, keepdims=True)
    rows = exact_hit.any(axis=1)
    M[rows] = exact_hit[rows].astype(float)
    return M


# ----------------------------------------------------------------- assembly --
def _uniform(lo: float, hi: float, width: float) -> list[float]:
    count = max(1, math.ceil((hi - lo) / width - 1e-9))
    return np.linspace(lo, hi, count + 1).tolist()


def _edges(S: _Setup, width: float, outer: float | None = None) -> tuple[np.ndarray, int]:
    """Panel edges in ``u = ln y`` and the number of omega panels (those below ``y_cut``).

    Width ``width`` in ``u``, except around the drop of psi (``y_cut/2`` to
    ``4 y_cut``), where the panels are ``_DROP / K`` wide in ``y`` if that is finer:
    there chi = psi e^(-envelope) still carries ``e^(K y)`` (psi ~ 1), and for
    ``lam = 1/10``, ``r = 0.9`` (``K y_cut = 32``) panels of width 0.5 left a
    residual ``1e-4`` just above ``y_cut``.  Above that (up to ``Y``) the width
    is ``outer`` if given (:func:`_resolved` narrows it where ``width`` does not resolve).
    """
    dy = _DROP / S.K
    lo = hi = S.y_cut
    while lo - dy > S.y_cut / 2 and math.log(lo / (lo - dy)) < width:
        lo -= dy
    while hi + dy < min(4 * S.y_cut, S.y_max) and math.log((hi + dy) / hi) < width:
        hi += dy
    fine = np.log(np.linspace(lo, hi, round((hi - lo) / dy) + 1)).tolist() if hi > lo else []
    fine = fine or [math.log(S.y_cut)]
    below = _uniform(math.log(S.y_min), fine[0], width)[:-1] if lo > S.y_min else []
    above = _uniform(fine[-1], math.log(S.y_max), width if outer is None else outer)[1:]
    edges = np.array(below + fine + above)
    n_om = int(np.searchsorted(edges, math.log(S.y_cut) - 1e-12))
    return edges, max(n_om, 1)


class _Grid:
    """The panels and the event rule of one discretisation."""

    def __init__(self, S: _Setup, n: int, width: float = _WIDTH, outer: float | None = None):
        self.S = S
        edges, n_om = _edges(S, width, outer)
        # the continuation past Y in proportion to finer outer panels (a polynomial of a
        # 1/8-wide panel continued 0.05 went negative at lam = 1/10, r = 19/20)
        self.reach = _REACH * min(1.0, (outer or width) / _WIDTH)
        self.panels = [
            _panel(a, b, n, k < n_om) for k, (a, b) in enumerate(itertools.pairwise(edges))
        ]
        self.edges = edges
        self.is_omega = np.array([P.omega for P in self.panels])
        self.lo, self.half = edges[:-1], (edges[1:] - edges[:-1]) / 2
        self.tref = -np.cos(np.pi * np.arange(n) / (n - 1))  # the panels' nodes on [-1, 1]
        self.bary = self.panels[0].bary
        self.edge_list, self.lo_list, self.half_list = (
            a.tolist() for a in (edges, self.lo, self.half)
        )
        self.offsets = np.arange(len(self.panels)) * n
        self.size = n * len(self.panels)
        # below the floor every alpha gain lands past Y, where omega = 1 exactly, so the
        # Gauss-Jacobi end panel integrates it without error; a floor set by x ~ 1
        # instead missed 0.5% of the gain for lam = 1/10 (omega saturates only near y_cut)
        floor = (S.y_min / S.y_max * (1 - S.p) ** -S.lam) ** (2 / S.lam)
        self.mu, self.w = _event_rule(S, max(min(floor, 1e-16), _MU_FLOOR))
        self.alpha = alpha_np(self.mu, S.p)  # Eq. (sp)
        self.beta = beta_np(self.mu, S.p)

    def affine(self, z: np.ndarray, weights: np.ndarray, y_row: float, want_omega: bool):
        """``sum_i weights_i f(z_i) = const + row . U``: f = omega / y_row^rho or psi / envelope.

        Beyond ``Y`` (and the short polynomial continuation) chi / envelope is
        frozen at its value at ``Y``: the weights there are below ``e^-30``.
        All points at once: the panels share one reference rule on [-1, 1], and the
        barycentric formula is invariant under each panel's affine map.
        """
        S = self.S
        scale = y_row**-S.rho if want_omega else 1.0
        u = np.log(z)
        last = len(self.panels) - 1
        which = np.searchsorted(self.edges, u, side="right") - 1
        which = np.clip(which, 0, last + 1)
        which[u <= self.edges[0]] = 0
        beyond = u > self.edges[-1] + self.reach
        inside = ~beyond  # a short polynomial continuation of the last panel past Y
        k = np.minimum(which[inside], last)
        zi, wi = z[inside], weights[inside]
        om = self.is_omega[k]
        if om.any() and not want_omega:  # pragma: no cover - arguments are >= y
            raise AssertionError("a chi row reached the omega panel")
        sign = -1.0 if want_omega else 1.0
        shift = 0.0 if want_omega else -S.envelope(y_row)
        factor = np.empty(zi.size)
        factor[om] = wi[om] * (zi[om] / y_row) ** S.rho
        chi = ~om
        factor[chi] = sign * scale * wi[chi] * np.exp(shift + S.envelope(zi[chi]))
        const = scale * wi[chi].sum() if want_omega else 0.0
        M = _reference_interp(self.tref, self.bary, (u[inside] - self.lo[k]) / self.half[k] - 1)
        idx = self.offsets[k][:, None] + np.arange(self.tref.size)[None, :]
        row = np.bincount(idx.ravel(), (factor[:, None] * M).ravel(), minlength=self.size)
        if beyond.any():
            zb = z[beyond]
            env = np.exp(shift + S.envelope(zb))  # chi / envelope frozen at Y
            row[-1] += sign * scale * np.sum(weights[beyond] * env)
            if want_omega:
                const += scale * weights[beyond].sum()
        return const, row

    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """The collocation matrix and right-hand side (ODE rows, then continuity rows)."""
        S = self.S
        A = np.zeros((self.size, self.size))
        rhs = np.zeros(self.size)
        i = 0
        for k, P in enumerate(self.panels):
            off, n = self.offsets[k], len(P.nodes)
            for j in range(n):
                if k > 0 and j == 0:  # continuity with the previous panel instead
                    self._continuity(A[i], rhs, i, k)
                    i += 1
                    continue
                if k == 0 and j == 0:  # inner end: omega regular, y^rho eta with eta' = 0
                    if S.rho == 0:  # 1D: omega(y_min) < 1e-30, log-normal
                        A[i, 0] = 1.0
                    else:
                        A[i, :n] = P.diff[0]
                    i += 1
                    continue
                y = math.exp(P.nodes[j])
                z = np.concatenate([y * self.alpha**-S.lam, y * self.beta**-S.lam])
                wz = np.concatenate([self.w * self.alpha**S.s, self.w * self.beta**S.s])
                const, gain = self.affine(z, wz, y, P.omega)
                if P.omega:  # y^(1-rho) [kappa omega' + omega - E(...)] = 0
                    A[i, off : off + n] = S.kappa * (S.rho * (np.arange(n) == j) + P.diff[j])
                    A[i, off + j] += y
                    A[i] -= y * gain
                    rhs[i] = y * const
                else:  # e^(-envelope) [kappa psi' + psi - E(...)] = 0
                    A[i, off : off + n] = S.kappa * P.diff[j] / y
                    A[i, off + j] += S.kappa * S.a * y**-S.nu
                    A[i] -= gain
                i += 1
        return A, rhs

    def _continuity(self, row: np.ndarray, rhs: np.ndarray, i: int, k: int) -> None:
        S = self.S
        left, right = self.panels[k - 1], self.panels[k]
        y = math.exp(right.lo)
        last = self.offsets[k - 1] + len(left.nodes) - 1
        first = self.offsets[k]
        if left.omega and right.omega:
            row[last], row[first] = 1.0, -1.0
        elif left.omega:  # y^rho eta = 1 - e^(-K y) chi
            row[last] = y**S.rho
            row[first] = math.exp(S.envelope(y))
            rhs[i] = 1.0
        else:
            row[last], row[first] = 1.0, -1.0


# ------------------------------------------------------------- the solution --
@dataclass(frozen=True)
class CutoffSolution:
    """A solved and verified cut-off scaling function ``phi_d`` (double precision).

    Attributes
    ----------
    lam, d, r : Fraction
        The parameter point.
    s : float
        ``sigma - d - lam``, the root of Eq. (root).
    kappa : float
        ``lam c / <mu^(lam/2)> = 2^-lam``: the normalisation of V.
    c : float
        The constant of Haff's law ``V'/V = -c V^lam`` (Eq. (Vhaff)) in that normalisation.
    rho : float
        The power of the small-x deficit in ``y = x^lam``: ``1 - phi ~ y^rho`` (``0`` in 1D).
    x_min, x_max : float
        The range of ``x`` the collocation covers (phi = 1 to every digit below ``x_min``).
    n : int
        Chebyshev nodes per panel.
    error : float
        Largest relative difference of phi and 1 - phi from the second resolution.
    residual : float
        Largest relative residual of the equation at the verification points.
    grid, values
        The discretisation and its nodal values (eta on omega panels, xi elsewhere).
    outer_width : float
        Width in ``u = ln y`` of the panels above the drop of psi (1/2, or finer
        where the 1/2 panels did not resolve the solution: small ``lam``, ``r`` near 1).
    """

    lam: Fraction
    d: Fraction
    r: Fraction
    s: float
    kappa: float
    c: float
    rho: float
    x_min: float
    x_max: float
    n: int
    error: float
    residual: float
    grid: _Grid
    values: np.ndarray
    outer_width: float = _WIDTH

    def _eval(self, y: float) -> tuple[bool, float]:
        """(True, eta) in the omega panels, (False, ln chi) elsewhere, at ``y = x^lam``."""
        G = self.grid
        u = math.log(y)
        if u > G.edges[-1] + G.reach:
            return False, math.log(self.values[-1])
        k = min(max(bisect.bisect_right(G.edge_list, u) - 1, 0), len(G.panels) - 1)
        P = G.panels[k]
        vals = self.values[G.offsets[k] : G.offsets[k] + P.nodes.size]
        diff = (u - G.lo_list[k]) / G.half_list[k] - 1.0 - G.tref  # on the reference panel
        if diff.all():
            q = G.bary / diff
            value = float(q @ vals / q.sum())
        else:  # at a node
            value = float(vals[int(np.argmin(np.abs(diff)))])
        return (True, value) if P.omega else (False, math.log(value))

    def _eval_du(self, y: float) -> tuple[bool, float, float]:
        """Like :meth:`_eval` with the u-derivative: (omega?, eta or chi, d/du)."""
        G = self.grid
        u = math.log(y)
        k = int(np.clip(np.searchsorted(G.edges, u, side="right") - 1, 0, len(G.panels) - 1))
        P = G.panels[k]
        vals = self.values[G.offsets[k] : G.offsets[k] + P.nodes.size]
        row = _interp(P, np.array([u]))[0]
        return P.omega, float(row @ vals), float(row @ (P.diff @ vals))

    def derivative(self, y) -> mpmath.mpf:
        """``d psi / dy`` from the derivative of the interpolant (``y_min <= y <= Y``)."""
        S = self.grid.S
        omega_form, v, v_u = self._eval_du(float(y))
        y = mpmath.mpf(y)
        if omega_form:  # omega = y^rho eta
            return -(y ** (self.rho - 1)) * (self.rho * v + v_u)
        envelope = mpmath.mpf(float(S.envelope(float(y))))
        return mpmath.exp(envelope) * (v_u / y + (S.a * float(y) ** -S.nu - S.K) * v)

    def psi(self, y) -> mpmath.mpf:
        """``psi(y) = phi(y^(1/lam))`` at the current mpmath precision (double-accurate)."""
        return 1 - self.omega(y) if float(y) <= self.grid.S.y_cut else self._psi_chi(y)

    def _psi_chi(self, y) -> mpmath.mpf:
        omega_form, value = self._eval(float(y))
        if omega_form:
            return 1 - mpmath.mpf(float(y)) ** self.rho * value
        return mpmath.exp(mpmath.mpf(value) + float(self.grid.S.envelope(float(y))))

    def omega(self, y) -> mpmath.mpf:
        """``1 - psi(y)``, accurate relative to itself for ``y >= y_min``."""
        yf = float(y)
        if yf <= 0:
            return mpmath.mpf(0)
        omega_form, value = self._eval(max(yf, self.grid.S.y_min))
        if omega_form:
            return mpmath.mpf(yf) ** self.rho * value
        return 1 - mpmath.exp(mpmath.mpf(value) + float(self.grid.S.envelope(float(y))))

    def phi(self, x) -> mpmath.mpf:
        """``phi_d(x)`` (no further checks; see :func:`phi_d`)."""
        return self.psi(mpmath.mpf(x) ** float(self.lam))


# ------------------------------------------------------------- verification --
def event_density(mu, lam: float, d: float):
    """Density of the impact ``mu`` given an event: Eq. (g) times the rate weight, normalised.

    ``mu^((lam-1)/2) (1 - mu)^((d-3)/2) / B((lam+1)/2, (d-1)/2)`` (numpy); tested
    against ``collision.angular_weight * rate_weight / mean_mu_power_mp``.

    Examples
    --------
    >>> round(float(event_density(0.3, 1.0, 3.0)), 12)  # uniform in 3D hard spheres
    1.0
    """
    b, a = (lam - 1) / 2, (d - 3) / 2
    return mu**b * (1 - mu) ** a / math.exp(betaln((lam + 1) / 2, (d - 1) / 2))


def _quadpack_average(S: _Setup, fn, y: float) -> tuple[float, float]:
    """E[fn(alpha, beta)] by adaptive Gauss-Kronrod (QUADPACK), breakpoints at the kernel scales.

    Independent of the collocation rule: ``alpha``, ``beta`` from the collision
    module (Eq. (sp)), the endpoint powers of the density as QUADPACK's
    algebraic weights, and breakpoints where the integrand changes: ``mu ~ 1/(K y)``
    (grazing beta gain), ``alpha^lam ~ K y`` (alpha gain reaching ``x ~ 1``),
    ``alpha^lam ~ y/Y`` (reaching past ``Y``, where omega = 1), ``1 - mu ~ p^2``
    (beta turning over as ``r -> 1``).  ``[lo, 1/2]`` is integrated in
    ``t = ln mu`` with breakpoints every unit (``4e-13`` where a step of 3 gave ``2e-9``).
    Returns the value and QUADPACK's error estimate.
    """
    if S.d == 1:
        return float(fn(1 - S.p, S.p)), 0.0
    b, a = (S.lam - 1) / 2, (S.d - 3) / 2

    def g(mu):
        mu = min(max(mu, 1e-300), 1.0)  # QUADPACK may sample the end points
        return fn(float(alpha_np(mu, S.p)), float(beta_np(mu, S.p)))  # Eq. (sp)

    grazing = 1 / (S.K * y * (1 - S.p**2))
    alpha_edge = (y * S.K * (1 - S.p) ** -S.lam) ** (2 / S.lam)
    alpha_out = (y / S.y_max * (1 - S.p) ** -S.lam) ** (2 / S.lam)
    lo = max(min(grazing, alpha_out) / 10, 1e-300)
    marks = {grazing, alpha_edge, *(1 - S.p**2 * f for f in (10.0, 1.0, 0.1))}
    t_body = sorted({math.log(m) for m in marks | {lo, 0.5} if lo <= m <= 0.5})
    t_body = sorted(set(t_body) | set(np.arange(t_body[0], t_body[-1], _T_STEP)))
    tail = sorted({0.5, 1.0} | {m for m in marks if 0.5 < m < 1})
    opts = {"epsabs": 0.0, "epsrel": 1e-13, "limit": 400}
    norm = math.exp(betaln((S.lam + 1) / 2, (S.d - 1) / 2))
    pieces = [  # (integrand, a, b, extra options)
        (lambda m: g(m) * (1 - m) ** a / norm, 0.0, lo, {"weight": "alg", "wvar": (b, 0)}),
        (lambda m: g(m) * m**b / norm, tail[-2], 1.0, {"weight": "alg", "wvar": (0, a)}),
    ]
    for t0, t1 in itertools.pairwise(t_body):
        pieces.append(
            (
                lambda t: event_density(math.exp(t), S.lam, S.d) * math.exp(t) * g(math.exp(t)),
                t0,
                t1,
                {},
            )
        )
    for m0, m1 in itertools.pairwise(tail[:-1]):
        pieces.append((lambda m: event_density(m, S.lam, S.d) * g(m), m0, m1, {}))
    total = err = 0.0
    with warnings.catch_warnings():  # roundoff limits: the estimate still enters the check
        warnings.simplefilter("ignore", integrate.IntegrationWarning)
        for f, lo_, hi_, extra in pieces:
            v, e = integrate.quad(f, lo_, hi_, **opts, **extra)
            total, err = total + v, err + e
    return total, err


def _scaled(sol: CutoffSolution, z: float, small: bool, y: float) -> float:
    """omega(z) (``small``) or psi(z) e^(K y), in double precision without underflow."""
    S = sol.grid.S
    omega_form, v = sol._eval(max(z, S.y_min))
    if small:
        return z**S.rho * v if omega_form else -math.expm1(v + float(S.envelope(z)))
    if omega_form:  # 1D below y_cut: psi = 1 - omega
        return (1 - z**S.rho * v) * math.exp(S.K * y)
    return math.exp(v + float(S.envelope(z)) + S.K * y)


def residual_d(sol: CutoffSolution, x: object) -> tuple[float, float]:
    """Relative residual of the equation for ``phi_d`` at ``x``, and the quadrature's error bound.

    Below ``y_cut`` the equation is written for ``omega = 1 - psi`` (the same
    linear equation, whose terms do not cancel there), above it for ``psi``:

        r = [kappa f' + f - E(alpha^s f(y alpha^-lam) + beta^s f(y beta^-lam))]
            / (|f| + |kappa f'|),

    with ``f'`` the derivative of the interpolant and the angular average by
    adaptive quadrature on the interpolant (:func:`_quadpack_average`),
    independent of the collocation rule.

    Examples
    --------
    >>> sol = solve_cutoff_d(1, 1, 0, verify=False)
    >>> res, err = residual_d(sol, "0.5")
    >>> abs(res) < 1e-12
    True
    """
    S = sol.grid.S
    y = float(exact(x, "x")) ** S.lam
    if not S.y_min <= y <= S.y_max:
        raise ParameterError("x", x, f"{sol.x_min:.3g} <= x <= {sol.x_max:.3g}")
    small = y <= S.y_cut and S.rho > 0  # in 1D omega is only absolutely accurate
    sign = -1.0 if small else 1.0
    df = sign * float(sol.derivative(y) * (1 if small else mpmath.exp(S.K * y)))
    fy = _scaled(sol, y, small, y)
    gain, err = _quadpack_average(
        S,
        lambda a, b: (
            a**S.s * _scaled(sol, y * a**-S.lam, small, y)
            + b**S.s * _scaled(sol, y * b**-S.lam, small, y)
        ),
        y,
    )
    norm = abs(fy) + abs(S.kappa * df)
    return (S.kappa * df + fy - gain) / norm, err / norm


# ------------------------------------------------------------------- solver --
def _solve_grid(S: _Setup, n: int, outer: float = _WIDTH) -> tuple[_Grid, np.ndarray]:
    G = _Grid(S, n, _WIDTH, outer)
    A, rhs = G.system()
    return G, np.linalg.solve(A, rhs)


def _check_points(S: _Setup, count: int) -> np.ndarray:
    """``count`` values of ``y`` spread log-uniformly over ``[2 y_min, Y / 1.2]``."""
    return np.exp(np.linspace(math.log(2 * S.y_min), math.log(S.y_max / 1.2), count))


def _resolution_error(a: CutoffSolution, b: CutoffSolution, ys: np.ndarray) -> float:
    """Largest relative difference of omega (below y_cut) or psi (above) between two solutions.

    Infinite when either has a non-positive ``chi`` node value (``ln chi`` undefined:
    an unresolved solution, met with the 1/2 outer panels at ``lam = 1/10``, ``r = 0.99``).
    """
    worst = 0.0
    for y in ys:
        try:
            if y <= a.grid.S.y_cut and a.rho > 0:
                va, vb = a.omega(y), b.omega(y)
            else:
                va, vb = a.psi(y), b.psi(y)
        except ValueError:  # math.log of a negative chi
            return math.inf
        worst = max(worst, float(abs(va - vb) / abs(vb)))
    return worst


def _make(P: Params, S: _Setup, n: int, outer: float = _WIDTH):
    G, U = _solve_grid(S, n, outer)
    c = S.kappa * mean_mu_power(S.lam / 2, S.d) / S.lam  # lam c / <mu^(lam/2)> = kappa
    return CutoffSolution(
        P.lam, P.d, P.r, S.s, S.kappa, c, S.rho,
        S.y_min ** (1 / S.lam), S.y_max ** (1 / S.lam), n, 0.0, 0.0, G, U, outer,
    )  # fmt: skip


def _resolved(P: Params, S: _Setup, n: int) -> tuple[CutoffSolution, float]:
    """The ``n``-node solution, the outer panels refined until ``n - 8`` nodes agree with it.

    Outer panels (above the drop of psi) of the widths ``_OUTER_WIDTHS`` in
    turn; the first width whose two resolutions agree to ``10^-MAX_DIGITS_D``
    is kept, else the last one (the caller's check then fails).  Every point
    of the grid in docs/cooling.md is resolved at the first width, 1/2.
    """
    for outer in _OUTER_WIDTHS:
        sol, coarse = _make(P, S, n, outer), _make(P, S, n - 8, outer)
        error = _resolution_error(coarse, sol, _check_points(S, 40))
        if error <= 10.0**-MAX_DIGITS_D:
            break
    return sol, error


def check_cutoff_d(lam: object, d: object, r: object) -> Params:
    """The checks of :func:`solve_cutoff_d` on ``(lam, d, r)``, without solving.

    Raises
    ------
    ParameterError
        As :func:`solve_cutoff_d` would, before any work (the CLI checks before it
        predicts the solve's time).

    Examples
    --------
    >>> check_cutoff_d(1, 3, 0).d
    Fraction(3, 1)
    """
    return _check(lam, d, r)


def clear_solutions() -> None:
    """Forget the cached solutions: the next :func:`solve_cutoff_d` solves (cost calibration).

    Examples
    --------
    >>> clear_solutions()
    """
    _solve_cached.cache_clear()


@functools.lru_cache(maxsize=32)
def _solve_cached(lam: Fraction, d: Fraction, r: Fraction, n: int, verify: bool):
    P = Params(d, lam, r)
    S = _setup(P)
    if not verify:
        return _make(P, S, n)
    sol, error = _resolved(P, S, n)
    worst = 0.0
    for y in _check_points(S, 20):
        res, quad_err = residual_d(sol, mpmath.mpf(float(y)) ** (1 / mpmath.mpf(S.lam)))
        worst = max(worst, abs(res), quad_err)
    if error > 10.0**-MAX_DIGITS_D or worst > RESIDUAL_TOL:
        raise VerificationError(
            f"phi_d(lam={lam}, d={d}, r={r}): resolution difference {error:.2g}, "
            f"residual {worst:.2g} (accepted 1e-{MAX_DIGITS_D}, {RESIDUAL_TOL:g})"
        )
    return CutoffSolution(**{**sol.__dict__, "error": error, "residual": worst})


def solve_cutoff_d(
    lam: object, d: object, r: object, *, n: int = _N_PANEL, verify: bool = True
) -> CutoffSolution:
    """Solve the cut-off equation for ``phi_d`` and verify the solution (cached).

    Parameters
    ----------
    lam : number
        Homogeneity index, ``0 < lam <= 1``.
    d : number
        Dimension: 1, 2 or 3.
    r : number
        Restitution coefficient, ``0 <= r < 1``.
    n : int, optional
        Chebyshev nodes per panel; the check solves again with ``n - 8``.
    verify : bool, optional
        Run the checks (resolution difference below ``10^-MAX_DIGITS_D`` and
        the residual of :func:`residual_d` below ``RESIDUAL_TOL`` at 20 points
        spread over ``x``), narrowing the outer panels (1/2, 1/8, 1/16) until
        the first passes.  ``False`` only for diagnostics (1/2 outer panels).

    Returns
    -------
    CutoffSolution
        With the measured ``error`` and ``residual``.

    Raises
    ------
    ParameterError
        A parameter out of range, or in the refused part of the corner
        (``lam < 1/4``, ``r >= 9/10`` in 2D, 3D, outside ``CORNER_RESOLVED``).
    VerificationError
        The checks failed (small ``lam`` with ``r`` near 1 is the hard corner).

    Examples
    --------
    >>> sol = solve_cutoff_d(1, 3, 0)
    >>> sol.residual < 1e-8 and sol.error < 1e-10
    True
    >>> round(sol.s, 10)  # sigma(3, 1, 0) - 4
    1.2336526144
    """
    P = _check(lam, d, r)
    if isinstance(n, bool) or not isinstance(n, int) or not 16 <= n <= 64:
        raise ParameterError("n", n, "an integer from 16 to 64")
    return _solve_cached(P.lam, P.d, P.r, n, bool(verify))


def _x_value(x: object, sol: CutoffSolution) -> float:
    xv = exact(x, "x")
    if xv < 0 or xv > Fraction(sol.x_max):
        raise ParameterError("x", x, f"0 <= x <= {sol.x_max:.6g} (phi_d < 1e-300 beyond)")
    return float(xv)


def phi_d(x: object, lam: object, d: object, r: object, *, digits: int = MAX_DIGITS_D):
    """The cut-off scaling function ``phi_d(x)`` in ``d = 1, 2, 3`` (double-precision solver).

    Normalised by ``phi_d(0) = 1`` and ``phi_d(x) = exp[-(2x)^lam + o(x^lam)]``
    (module docstring); at ``d = 1``, ``r = 0`` it is the paper's Eq. (phix-g).

    Parameters
    ----------
    x : number
        ``0 <= x <= x_max`` (``phi_d(x_max) ~ e^-700``).
    lam, d, r : number
        As for :func:`solve_cutoff_d`.
    digits : int, optional
        Significant digits, at most ``MAX_DIGITS_D`` (what the verification covers).

    Returns
    -------
    mpmath.mpf
        ``phi_d(x)`` rounded to ``digits`` significant digits.

    Examples
    --------
    >>> import mpmath
    >>> from cascade_theory.cooling.cutoff import phi
    >>> print(mpmath.nstr(phi_d(1, 1, 1, 0), 10), mpmath.nstr(phi(1, 1, digits=10), 10))
    0.4055965667 0.4055965667
    >>> print(mpmath.nstr(phi_d(1, 1, 3, 0), 10))
    0.7378607532
    """
    digits = check_digits(digits)
    if digits > MAX_DIGITS_D:
        raise ParameterError("digits", digits, f"1 <= digits <= {MAX_DIGITS_D} (double precision)")
    sol = solve_cutoff_d(lam, d, r)
    xv = _x_value(x, sol)
    with mpmath.workdps(digits + 5):
        value = mpmath.mpf(1) if xv == 0 else sol.phi(mpmath.mpf(xv))
    with mpmath.workdps(digits):
        return +value


def one_minus_phi_d(x: object, lam: object, d: object, r: object, *, digits: int = MAX_DIGITS_D):
    """``1 - phi_d(x)``, accurate relative to itself for ``x >= x_min`` (power law below).

    Examples
    --------
    >>> import mpmath
    >>> print(mpmath.nstr(one_minus_phi_d("0.01", 1, 3, 0), 8))
    2.1056173e-8
    """
    digits = check_digits(digits)
    if digits > MAX_DIGITS_D:
        raise ParameterError("digits", digits, f"1 <= digits <= {MAX_DIGITS_D} (double precision)")
    sol = solve_cutoff_d(lam, d, r)
    xv = _x_value(x, sol)
    if 0 < xv < sol.x_min:
        raise ParameterError("x", x, f"x = 0 or x >= {sol.x_min:.3g} (x_min of the solution)")
    with mpmath.workdps(digits + 5):
        value = mpmath.mpf(0) if xv == 0 else sol.omega(mpmath.mpf(xv) ** float(sol.lam))
    with mpmath.workdps(digits):
        return +value


# --------------------------------------------------------------- asymptotics --
def tail_power(lam: object, d: object, r: object) -> float:
    """The power ``a`` of the large-x prefactor: ``phi_d ~ D x^a e^(-2x)`` for ``lam = 1``.

    For ``lam < 1`` the same ``a`` sets the stretched correction
    ``exp[a x^(lam (1-lam)/2) / (1 - nu)]``; zero in one dimension.

    Examples
    --------
    >>> round(tail_power(1, 3, 0), 12), tail_power(1, 1, 0)
    (2.666666666667, 0.0)
    """
    P = _check(lam, d, r)
    return tail_rate(float(P.lam), float(P.d), float(P.p))


def small_x_power(lam: object, d: object, r: object) -> float:
    """The power of the small-x deficit, ``1 - phi_d ~ C x^(s + 1 + 2 lam)`` (``d > 1``).

    Examples
    --------
    >>> round(small_x_power(1, 3, 0), 10)  # s + 3 with s = sigma(3, 1, 0) - 4
    4.2336526144
    """
    P = _check(lam, d, r)
    if P.d == 1:
        raise ParameterError("d", d, "d = 2 or 3", reason="in 1D the deficit is log-normal")
    s = float(sigma(P, None, None, digits=20)) - float(P.d + P.lam)
    return s + 1 + 2 * float(P.lam)


@dataclass(frozen=True)
class CutoffAsymptotics:
    """The asymptotics of ``phi_d``: derived values next to those measured on the solution.

    Attributes
    ----------
    c : float
        Haff's constant of ``V'/V = -c V^lam`` in the normalisation of V used here.
    tail_rate, tail_rate_measured : float
        ``a`` of ``(ln phi e^((2x)^lam))' ~ a y^-nu`` in ``y = x^lam``: derived, and
        ``L(y) y^nu`` measured at ``y_tail``.
    nu, nu_measured : float
        ``(lam+1)/2`` and ``-d ln L / d ln y`` at ``y_tail``.
    y_tail : float
        Where the tail was measured (``Y/2``).
    tail_amplitude : float
        ``D`` of ``phi ~ D x^a e^(-2x)`` at ``y_tail`` (``lam = 1``; nan otherwise).
    small_power, small_power_measured : float
        Power of ``1 - phi`` in ``x``: ``s + 1 + 2 lam`` and the local slope at ``x_small``.
    x_small : float
        Where the small-x slope was measured.
    tail_rate_extrapolated : float
        ``L(y) y^nu`` at 12 points of ``[Y/16, Y/1.5]`` fitted by ``a + b t + c t^2``,
        ``t = y^-nu`` (the corrections of Sec. 2 of docs/cooling.md), extrapolated to ``t = 0``.
    small_amplitude, small_amplitude_predicted : float
        ``C`` of ``1 - psi ~ C y^rho`` measured at ``y_min``, and predicted from the
        solution by ``C = 2 J / (lam rho kappa B q^(lam+1))``, ``J = int_0^oo t^-rho omega dt``.
    """

    c: float
    tail_rate: float
    tail_rate_measured: float
    nu: float
    nu_measured: float
    y_tail: float
    tail_amplitude: float
    small_power: float
    small_power_measured: float
    x_small: float
    small_amplitude: float
    small_amplitude_predicted: float
    tail_rate_extrapolated: float = math.nan


def log_slope(f, y: float, h: float = 1e-3) -> float:
    """The local power ``d ln f / d ln y`` at ``y``, by a central difference in ``ln y``.

    Parameters
    ----------
    f : callable
        A positive function of ``y`` (float or mpmath in, number out), e.g.
        :meth:`CutoffSolution.omega`.
    y : float
        Where, ``y > 0``.
    h : float, optional
        The step in ``ln y`` (the error is ``O(h^2)`` times the third log-derivative).

    Returns
    -------
    float

    Examples
    --------
    >>> round(log_slope(lambda y: y**3.5, 2.0), 6)
    3.5
    >>> sol = solve_cutoff_d(1, 3, 0)  # 1 - phi_d ~ x^(s + 3) in 3D hard spheres
    >>> abs(log_slope(sol.omega, 1e-4) - small_x_power(1, 3, 0)) < 2e-3
    True
    """
    if not y > 0:
        raise ParameterError("y", y, "y > 0")
    up, down = f(y * math.exp(h)), f(y * math.exp(-h))
    return float((mpmath.log(up) - mpmath.log(down)) / (2 * h))


def _tail_measurement(sol: CutoffSolution) -> tuple[float, float, float]:
    S = sol.grid.S

    def L(y):  # (ln psi e^(K y))' = psi'/psi + K
        return sol.derivative(y) / sol.psi(y) + S.K

    y = S.y_max / 2
    nu_measured = -log_slope(L, y)
    amplitude = math.nan
    if S.lam == 1:
        amplitude = float(sol.psi(y) * mpmath.exp(S.K * y) * mpmath.mpf(y) ** -S.a)
    return float(L(y) * y**S.nu), nu_measured, amplitude


def tail_rate_profile(sol: CutoffSolution, ys) -> np.ndarray:
    """``L(y) y^nu`` at each ``y``, ``L = (ln psi e^(K y))'``: tends to ``a`` as ``y -> oo``.

    Examples
    --------
    >>> sol = solve_cutoff_d(1, 3, 0)
    >>> [round(float(v), 2) for v in tail_rate_profile(sol, [50.0, 300.0])]
    [2.62, 2.66]
    """
    S = sol.grid.S
    return np.array([float(sol.derivative(y) / sol.psi(y) + S.K) * y**S.nu for y in ys])


def _tail_extrapolated(sol: CutoffSolution) -> float:
    S = sol.grid.S
    ys = np.exp(np.linspace(math.log(S.y_max / 16), math.log(S.y_max / 1.5), 12))
    coef = np.polynomial.polynomial.polyfit(ys**-S.nu, tail_rate_profile(sol, ys), 2)
    return float(coef[0])


def _small_amplitude_predicted(sol: CutoffSolution) -> float:
    """C from the alpha-gain source: omega(y) ~ [2 J / (lam rho kappa B q^(lam+1))] y^rho."""
    S = sol.grid.S
    C0 = float(sol.omega(S.y_min) / mpmath.mpf(S.y_min) ** S.rho)
    with mpmath.workdps(20):
        body = mpmath.quad(
            lambda t: mpmath.exp(t) ** (1 - S.rho) * sol.omega(mpmath.exp(t)),
            [*np.arange(math.log(S.y_min), math.log(S.y_max), 1.0).tolist(), math.log(S.y_max)],
        )
        J = C0 * S.y_min + body + mpmath.mpf(S.y_max) ** (1 - S.rho) / (S.rho - 1)
    B = math.exp(betaln((S.lam + 1) / 2, (S.d - 1) / 2))
    q = 1 - S.p
    return float(2 * J / (S.lam * S.rho * S.kappa * B * q ** (S.lam + 1)))


def measure_asymptotics(lam: object, d: object, r: object) -> CutoffAsymptotics:
    """Derive and measure the large-x and small-x forms of ``phi_d`` (``d = 2, 3``).

    Examples
    --------
    >>> A = measure_asymptotics(1, 3, 0)
    >>> abs(A.tail_rate_measured / A.tail_rate - 1) < 0.05
    True
    >>> abs(A.small_power_measured - A.small_power) < 1e-3
    True
    """
    P = _check(lam, d, r)
    if P.d == 1:
        raise ParameterError("d", d, "d = 2 or 3", reason="1D has the exact series (cutoff.py)")
    sol = solve_cutoff_d(lam, d, r)
    S = sol.grid.S
    rate, nu_measured, amplitude = _tail_measurement(sol)
    y_small = math.sqrt(S.y_min * S.mean * _CUT_1D)  # deep in the omega panels
    slope = log_slope(sol.omega, y_small) * S.lam  # in x: d ln / d ln x = lam d ln / d ln y
    C = float(sol.omega(S.y_min) / mpmath.mpf(S.y_min) ** S.rho)
    return CutoffAsymptotics(
        sol.c, S.a, rate, S.nu, nu_measured, S.y_max / 2, amplitude,
        small_x_power(lam, d, r), slope, y_small ** (1 / S.lam), C,
        _small_amplitude_predicted(sol), _tail_extrapolated(sol),
    )  # fmt: skip
