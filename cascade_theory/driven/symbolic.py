"""Symbolic derivations and proofs (sympy), certified signs (Arb).

Each function re-derives one statement of the paper and returns a
:class:`Derivation`: what the paper says, what was shown, how (``"sympy
proof"``, ``"certified sign"``, ``"checked to N digits"``) and, where the
paper's wording needs it, a qualification.  :func:`prove_all` runs the suite;
``cascade-theory prove`` prints it and the claims ledger reuses it.

How an inequality is proved
---------------------------
On the box ``0 <= t, p <= 1`` (``t = mu^(1/2)``) an expression is shown to
be non-negative by :func:`nonnegative_on_box`: sympy factors it, and every
factor is either an even power or *multi-affine* (of degree at most one in
each variable, possibly after the substitution ``T = t^2`` or ``P = p^2``,
which maps the box onto itself).  A multi-affine function takes its extreme
values at the vertices of a box, so checking the factor's sign at the
vertices, in exact rational arithmetic, proves it on the whole box; the zero
set of the product is the union of the factors' zero sets.  Nothing is
sampled.
"""

from __future__ import annotations

import functools
import itertools
import random
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from fractions import Fraction

import mpmath

from ..collision import PaperModel, collision_symbols, stretching_expressions
from ..core.precision import VerificationError

__all__ = [
    "PROOF_STATUSES",
    "Derivation",
    "certified_ms_sign",
    "derivation_ids",
    "ms_sign_change_mu",
    "nonnegative_on_box",
    "prove",
    "prove_all",
]

PROOF_STATUSES = ("proved", "certified", "checked", "failed")


@dataclass(frozen=True)
class Derivation:
    """The outcome of one symbolic derivation or certified check.

    ``qualification`` is set when the paper's statement needs one (an omitted
    equality case, a strict inequality that is not strict); ``contradicts`` when
    what was shown contradicts the printed statement (the qualification then
    gives the corrected one); ``note`` holds remarks that do not change it.
    """

    id: str
    section: str
    paper: str
    shown: str
    status: str
    method: str
    qualification: str = ""
    note: str = ""
    contradicts: bool = False
    evidence: list[str] = field(default_factory=list)
    seconds: float = 0.0

    def as_dict(self) -> dict:
        """The derivation as a JSON-ready dictionary."""
        return asdict(self)


# ------------------------------------------------------------ the prover ----
def _sympy():
    import sympy

    return sympy


def _box_symbols():
    S = _sympy()
    t = S.Symbol("t", nonnegative=True)  # t = mu^(1/2)
    _, p = collision_symbols()
    return t, p


def _multiaffine_nonneg(f, variables) -> bool | None:
    """Sign of a factor on the unit box: True if >= 0, False if not, None if unknown."""
    S = _sympy()
    candidates = [dict()]
    for v in variables:  # also try v^2 -> V where f is even in v
        if f.subs(v, -v).expand() == f.expand():
            candidates = [dict(c) for c in candidates] + [
                dict(c, **{str(v): v}) for c in candidates
            ]
    for squared in candidates:
        g = f
        vs = []
        for v in variables:
            if str(v) in squared:
                V = S.Symbol(f"{v}2", nonnegative=True)
                g = S.expand(g).subs(v**2, V)
                if g.has(v):
                    break
                vs.append(V)
            else:
                vs.append(v)
        else:
            poly = S.Poly(S.expand(g), *vs)
            if all(poly.degree(v) <= 1 for v in vs):
                vertex_values = [
                    g.subs(dict(zip(vs, corner, strict=True)))
                    for corner in itertools.product((0, 1), repeat=len(vs))
                ]
                return all(val >= 0 for val in vertex_values)
    return None


def nonnegative_on_box(expr, variables=None):
    """Prove ``expr >= 0`` on the unit box of ``variables`` (default ``t, p``).

    Returns ``(proved, factored, zero_set)``: whether the proof succeeded, the
    factored form sympy found, and the factors whose zeros make up the
    equality set (each as ``"factor = 0"``).

    Examples
    --------
    >>> import sympy
    >>> t, p = sympy.symbols("t p", nonnegative=True)
    >>> nonnegative_on_box(2 * (1 - p) * t - 2 * (1 - p) * t**2, (t, p))
    (True, 2*t*(p - 1)*(t - 1), ['p = 1', 't = 0', 't = 1'])
    >>> nonnegative_on_box(t - p, (t, p))[0]
    False
    """
    S = _sympy()
    if variables is None:
        variables = _box_symbols()
    factored = S.factor(S.expand(expr))
    coeff, factors = S.factor_list(S.expand(expr), *variables)
    sign = 1 if coeff > 0 else -1 if coeff < 0 else 0
    if sign == 0:
        return True, factored, ["identically zero"]
    zero_set = []
    for base, power in factors:
        if power % 2 == 0:
            zero_set.append(_tidy_zero(base, variables))
            continue
        nonneg = _multiaffine_nonneg(base, variables)
        if nonneg is None:
            nonneg_neg = _multiaffine_nonneg(-base, variables)
            if nonneg_neg is None:
                return False, factored, []
            sign = -sign
        elif not nonneg:
            nonneg_neg = _multiaffine_nonneg(-base, variables)
            if not nonneg_neg:
                return False, factored, []
            sign = -sign
        zero_set.append(_tidy_zero(base, variables))
    return sign > 0, factored, list(dict.fromkeys(zero_set))  # unique, in order


def _tidy_zero(base, variables) -> str:
    S = _sympy()
    free = [v for v in variables if base.has(v)]
    if len(free) == 1:
        roots = S.solve(base, free[0])
        if len(roots) == 1:
            return f"{free[0]} = {roots[0]}"
    return f"{base} = 0"


def _zero_names(zero_set: list[str]) -> list[str]:
    names = {"t = 0": "mu = 0", "t = 1": "mu = 1"}
    return [names.get(z, z) for z in zero_set]


def _monotone_power_lemma():
    """``x^s`` is non-increasing and convex in ``s`` for ``0 < x <= 1`` (``x = e^(-y)``)."""
    S = _sympy()
    y = S.Symbol("y", nonnegative=True)
    s = S.Symbol("s", real=True)
    first = S.diff(S.exp(-y * s), s)
    second = S.diff(S.exp(-y * s), s, 2)
    return bool(first.is_nonpositive) and bool(second.is_nonnegative), first, second


# -------------------------------------------------------------- registry ----
_REGISTRY: list[tuple[str, Callable[[], Derivation]]] = []


def _derivation(did: str):
    def register(fn):
        @functools.cache
        def timed() -> Derivation:
            start = time.perf_counter()
            result = fn()
            assert result.id == did and result.status in PROOF_STATUSES
            return Derivation(**{**asdict(result), "seconds": time.perf_counter() - start})

        _REGISTRY.append((did, timed))
        return timed

    return register


def derivation_ids() -> list[str]:
    """Identifiers of the symbolic suite, in order.

    Examples
    --------
    >>> derivation_ids()[:3]
    ['stretching-parameters', 'ineq-sum', 'ineq-squares']
    """
    return [did for did, _ in _REGISTRY]


def prove(did: str) -> Derivation:
    """Run one derivation of the suite by its identifier (cached per process)."""
    for key, fn in _REGISTRY:
        if key == did:
            return fn()
    raise KeyError(f"no derivation {did!r}; known: {', '.join(derivation_ids())}")


def prove_all(progress: Callable[[str], None] | None = None) -> list[Derivation]:
    """Run the whole symbolic suite and return the results in order."""
    out = []
    for did, fn in _REGISTRY:
        if progress is not None:
            progress(did)
        out.append(fn())
    return out


def _status(ok: bool, kind: str = "proved") -> str:
    return kind if ok else "failed"


# ------------------------------------------------------------ Sec. IV B -----
@_derivation("stretching-parameters")
def _stretching() -> Derivation:
    S = _sympy()
    mu, p = collision_symbols()
    a, b = stretching_expressions()
    typed_a = (1 - p) * S.sqrt(mu)  # Eq. (sp), as printed
    typed_b = S.sqrt(1 - (1 - p**2) * mu)
    same = S.simplify(a - typed_a) == 0 and S.simplify(b**2 - typed_b**2) == 0
    # Energy loss and normal restitution of Eq. (rule) with general u1, u2 (2D plane suffices
    # for the normal part; energy uses kinetic energy (1/2) v^2 per particle).
    x1, y1, x2, y2 = S.symbols("x1 y1 x2 y2", real=True)
    n = S.Matrix([1, 0])
    u1, u2 = S.Matrix([x1, y1]), S.Matrix([x2, y2])
    v1 = u1 - (1 - p) * (u1 - u2).dot(n) * n  # Eq. (rule)
    v2 = u2 + (1 - p) * (u1 - u2).dot(n) * n
    loss = S.expand((u1.dot(u1) + u2.dot(u2) - v1.dot(v1) - v2.dot(v2)) / 2)
    loss_ok = S.simplify(loss - p * (1 - p) * ((u1 - u2).dot(n)) ** 2) == 0
    r = 1 - 2 * p
    rest_ok = S.simplify((v1 - v2).dot(n) + r * (u1 - u2).dot(n)) == 0
    ok = same and loss_ok and rest_ok
    return Derivation(
        "stretching-parameters",
        "IV B, Eqs. (rule), (sp)",
        "alpha = (1-p) mu^(1/2), beta = [1 - (1-p^2) mu]^(1/2); the normal relative velocity "
        "is reversed with factor r = 1 - 2p; the energy dissipated is p(1-p)|(u1-u2).n|^2.",
        f"From Eq. (rule) with u2 = 0: alpha = {a}, beta = {b}, identical to Eq. (sp); for "
        f"general u1, u2 the energy loss is {S.factor(loss)} and (v1-v2).n = -(1-2p)(u1-u2).n.",
        _status(ok),
        "sympy proof",
        note="The energy loss p(1-p)|(u1-u2).n|^2 is that of the kinetic energy (1/2)|v|^2 per "
        "particle (unit mass).",
    )


def _ineq_sum_proof():
    S = _sympy()
    t, p = _box_symbols()
    a = (1 - p) * t  # alpha with mu = t^2
    b2 = 1 - (1 - p**2) * t**2
    one_minus_a = nonnegative_on_box(1 - a)
    diff = nonnegative_on_box(S.expand(b2 - (1 - a) ** 2))
    return one_minus_a, diff


@_derivation("ineq-sum")
def _ineq_sum() -> Derivation:
    one_minus_a, diff = _ineq_sum_proof()
    ok = one_minus_a[0] and diff[0]
    zeros = _zero_names(diff[2])
    return Derivation(
        "ineq-sum",
        "IV B, Eq. (ineq a)",
        "alpha + beta >= 1, with equality in one dimension (mu = 1).",
        f"1 - alpha >= 0 and beta^2 - (1 - alpha)^2 = {diff[1]} >= 0 on 0 <= mu, p <= 1 "
        f"(t = mu^(1/2)), hence beta >= 1 - alpha. Equality iff {' or '.join(zeros)}.",
        _status(ok),
        "sympy proof",
        "Equality holds for mu = 1 (as stated) and also for mu = 0 (grazing impact) and p = 1 "
        "(r = -1, outside 0 <= r < 1). Elastic collisions (p = 0) are not an equality case "
        "of this inequality; they are one of Eq. (ineq b).",
    )


@_derivation("ineq-squares")
def _ineq_squares() -> Derivation:
    S = _sympy()
    t, p = _box_symbols()
    expr = S.expand(1 - (1 - p) ** 2 * t**2 - (1 - (1 - p**2) * t**2))
    ok, factored, zero_set = nonnegative_on_box(expr)
    zeros = _zero_names(zero_set)
    return Derivation(
        "ineq-squares",
        "IV B, Eq. (ineq b)",
        "alpha^2 + beta^2 <= 1, with equality for elastic collisions (p = 0).",
        f"1 - alpha^2 - beta^2 = {factored} >= 0 on the box. Equality iff {' or '.join(zeros)}.",
        _status(ok),
        "sympy proof",
        "Equality holds for p = 0 (as stated) and also for mu = 0 (grazing) and p = 1. "
        "Head-on collisions (mu = 1) are not an equality case of this inequality for 0 < p < 1.",
    )


def _unit_interval_proofs():
    """0 <= alpha <= 1 and 0 <= beta <= 1 on the box (via alpha, 1-alpha, beta^2, 1-beta^2)."""
    t, p = _box_symbols()
    a = (1 - p) * t
    b2 = 1 - (1 - p**2) * t**2
    return [nonnegative_on_box(e)[0] for e in (a, 1 - a, b2, 1 - b2)]


@functools.cache
def _ms_equality_sets():
    """Solve alpha, beta in {0, 1} with alpha + beta = 1 on the box (the M_s = 0 set)."""
    S = _sympy()
    t, p = _box_symbols()
    a = (1 - p) * t
    b2 = 1 - (1 - p**2) * t**2
    found = []
    for av, bv in ((0, 1), (1, 0)):
        for sol in S.solve([a - av, b2 - bv**2], [t, p], dict=True):
            found.append({str(k): v for k, v in sol.items()})
    return found


@_derivation("ms-signs")
def _ms_signs() -> Derivation:
    unit = _unit_interval_proofs()
    lemma_ok, first, second = _monotone_power_lemma()
    sum_ok = all(x[0] for x in _ineq_sum_proof())
    t, p = _box_symbols()
    squares_ok = prove("ineq-squares").status == "proved"
    eq_sets = _ms_equality_sets()
    ok = all(unit) and lemma_ok and sum_ok and squares_ok
    sets = "; ".join(", ".join(f"{k} = {v}" for k, v in sorted(s.items())) for s in eq_sets)
    zeros_1 = " or ".join(_zero_names(_ineq_sum_proof()[1][2]))
    t, p = _box_symbols()
    zeros_2 = " or ".join(
        _zero_names(nonnegative_on_box(2 * p * (1 - p) * t**2)[2])
    )  # 1 - alpha^2 - beta^2
    return Derivation(
        "ms-signs",
        "IV B",
        "M_s = alpha^s + beta^s - 1 is positive for s <= 1 and negative for s >= 2.",
        "0 <= alpha, beta <= 1 (box proofs); for 0 < x <= 1, d/ds x^s = "
        f"{first} <= 0 (x = e^-y, y >= 0), so x^s >= x for s <= 1 and x^s <= x^2 for s >= 2. "
        "Hence M_s >= alpha + beta - 1 >= 0 for 0 < s <= 1 and M_s <= alpha^2 + beta^2 - 1 <= 0 "
        f"for s >= 2. For s != 1, 2, M_s = 0 exactly where alpha, beta are 0 and 1: {sets} "
        f"(t = mu^(1/2)); M_1 = 0 iff {zeros_1}; M_2 = 0 iff {zeros_2}.",
        _status(ok),
        "sympy proof",
        "The signs are non-strict: M_s vanishes at grazing impact (mu = 0) for every s, at "
        "mu = 1 for s = 1 and at p = 0 for s = 2. They are strict for 0 < mu < 1 and 0 < p < 1 "
        "(for s = 1 and s = 2 included), which is all the bounds on sigma need, since the "
        "equality set has measure zero for d > 1.",
        evidence=[f"d^2/ds^2 x^s = {second} >= 0: M_s is convex in s"],
    )


def certified_ms_sign(
    s: Fraction, mu: Fraction, p: Fraction, prec: int = 256, *, model=PaperModel
) -> int:
    """Sign of ``M_s(mu, p)`` proved with Arb ball arithmetic: +1, -1, or 0 if exactly zero.

    ``M_s`` comes from the collision model (``model.m_s_arb``; the paper's by
    default), the one definition of Eq. (sp).

    Raises :class:`~cascade_theory.core.precision.VerificationError` if the ball
    contains zero and the point is not one where ``M_s`` vanishes exactly.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> certified_ms_sign(F(3, 2), F(1), F(1, 2))  # 1D: 2^(-1/2) - 1 < 0
    -1
    >>> certified_ms_sign(F(3, 2), F(1, 10**4), F(1, 2))  # grazing: M_s ~ (1-p)^s mu^(s/2) > 0
    1
    """
    from ..core.precision import arb_workdps, to_arb

    if mu == 0 or p == 1 or (mu == 1 and p == 0):
        return 0  # alpha, beta in {0, 1} with alpha + beta = 1: M_s = 0 exactly
    # M_s ~ mu^(s/2) near grazing: the cancellation in beta^s - 1 costs log2(1/mu) bits.
    bits = max(prec, 2 * (mu.denominator.bit_length() - mu.numerator.bit_length()) + 64)
    for _ in range(4):
        with arb_workdps(int(bits * 0.30103) + 5):
            s_, mu_, p_ = to_arb(s), to_arb(mu), to_arb(p)
            value = model.m_s_arb(s_, mu_, p_)  # Sec. IV B, Eq. (sp)
            if value > 0:
                return 1
            if value < 0:
                return -1
        bits *= 2
    raise VerificationError(f"sign of M_s at s={s}, mu={mu}, p={p} not resolved at {bits} bits")


def _grazing_threshold(s: float, p: float) -> float:
    """Leading-order edge of the M_s > 0 region at grazing impact (1 < s < 2)."""
    c1 = mpmath.mpf(1 - p) ** s
    c2 = mpmath.mpf(s) * (1 - mpmath.mpf(p) ** 2) / 2
    return (c1 / c2) ** (2 / (2 - mpmath.mpf(s)))


def _positive_mu(s: Fraction, p: Fraction) -> Fraction:
    """A grazing mu where M_s > 0 for 1 < s < 2: M_s ~ (1-p)^s t^s - s(1-p^2) t^2 / 2."""
    c1 = (1 - float(p)) ** float(s)
    c2 = float(s) * (1 - float(p) ** 2) / 2
    t = (c1 / (4 * c2)) ** (1 / (2 - float(s)))
    k = max(1, int(-mpmath.log(t, 2)) + 1)
    return Fraction(1, 4**k)  # mu = t^2 with t = 2^-k


_S_GRID = [Fraction(11, 10), Fraction(5, 4), Fraction(3, 2), Fraction(7, 4), Fraction(19, 10)]
_S_GRID += [Fraction(199, 100)]
_P_GRID = [Fraction(1, 20), Fraction(1, 4), Fraction(1, 2)]


@_derivation("ms-mixed-sign")
def _ms_mixed() -> Derivation:
    rows, ok = [], True
    for s in _S_GRID:
        for p in _P_GRID:
            mu_pos = _positive_mu(s, p)
            plus = certified_ms_sign(s, mu_pos, p)
            minus = certified_ms_sign(s, Fraction(1), p)
            ok = ok and plus == 1 and minus == -1
            rows.append(
                f"s={s}, p={p}: M_s(mu=2^-{mu_pos.denominator.bit_length() - 1}) > 0, M_s(mu=1) < 0"
            )
    # Elastic collisions: M_s >= 0 for all s <= 2, since alpha^2 + beta^2 = 1.
    elastic_ok = all(
        certified_ms_sign(s, Fraction(k, 8), Fraction(0)) == 1 for s in _S_GRID for k in range(1, 8)
    )
    return Derivation(
        "ms-mixed-sign",
        "IV B",
        "For 1 < s < 2, M_s may be either positive or negative, depending on the impact angle.",
        f"Both signs certified with Arb for {len(_S_GRID)} values of s in (1, 2) and "
        f"p in {{{', '.join(map(str, _P_GRID))}}}: positive at grazing mu, negative at mu = 1.",
        _status(ok and elastic_ok, "certified"),
        "certified sign",
        "Both signs need inelastic collisions (p > 0): for p = 0, alpha^2 + beta^2 = 1 makes "
        "M_s >= 0 for every s <= 2 (certified at 7 angles for each s). Near s = 2 the positive "
        f"region shrinks: to leading order M_s > 0 needs mu < (c1/c2)^(2/(2-s)) with "
        f"c1 = (1-p)^s, c2 = s(1-p^2)/2, which is {mpmath.nstr(_grazing_threshold(1.99, 0.5), 2)} "
        "at s = 1.99, p = 1/2.",
        evidence=rows,
    )


def ms_sign_change_mu(s: float, p: float, *, model=PaperModel) -> float:
    """The impact ``mu`` in (0, 1) where ``M_s`` changes sign, for ``1 < s < 2``, ``0 < p < 1``.

    Found by bracketing in ``log mu`` (the positive region is very thin near
    ``s = 2``); double precision, for maps and figures.  ``M_s`` is the
    model's (``model.m_s_mp``; the paper's by default).

    Examples
    --------
    >>> round(ms_sign_change_mu(1.5, 0.5), 6)  # M_s = 0 there (tests: Eq. (sp) typed in)
    0.147345
    """
    if not (1 < s < 2 and 0 < p < 1):
        from ..core.params import ParameterError

        name, value = ("s", s) if not 1 < s < 2 else ("p", p)
        raise ParameterError(name, value, "1 < s < 2 and 0 < p < 1")
    mu_pos = _positive_mu(Fraction(s), Fraction(p))
    depth = mu_pos.denominator.bit_length() * 0.30103  # M_s ~ mu^(s/2): digits cancelled
    with mpmath.workdps(int(depth) + 30):
        s_, p_ = mpmath.mpf(s), mpmath.mpf(p)

        def m(logmu):
            return model.m_s_mp(s_, mpmath.exp(logmu), p_)  # Sec. IV B, Eq. (sp)

        lo, hi = mpmath.log(mpmath.mpf(mu_pos.numerator) / mu_pos.denominator), mpmath.mpf(0)
        if not (m(lo) > 0 > m(hi)):
            raise VerificationError(f"no sign change of M_s bracketed at s={s}, p={p}")
        for _ in range(200):  # bisection in log mu: robust, 1e-16 relative in mu is plenty
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if m(mid) > 0 else (lo, mid)
            if hi - lo < 1e-17:
                break
        return float(mpmath.exp((lo + hi) / 2))


# -------------------------------------------------------------- Sec. V ------
@_derivation("sigma-1d-derivation")
def _sigma_1d() -> Derivation:
    S = _sympy()
    v, p, q, lam, sig = S.symbols("v p q lambda sigma", positive=True)
    f = S.Lambda(v, v**-sig)  # Eq. (powerlaw)
    rhs = v**lam * (f(v / p) / p ** (1 + lam) + f(v / q) / q ** (1 + lam) - f(v))  # Eq. (lbe-1d)
    condition = S.expand(S.powsimp(S.expand_power_base(rhs / v ** (lam - sig), force=True)))
    condition = S.powsimp(condition, force=True)
    expected = p ** (sig - 1 - lam) + q ** (sig - 1 - lam) - 1
    cond_ok = S.simplify(condition - expected) == 0
    s = S.Symbol("s", positive=True)
    root_ok = S.simplify((p**s + q**s - 1).subs(s, 1).subs(q, 1 - p)) == 0
    a, b = S.symbols("a b", positive=True)  # p = e^-a, q = e^-b with 0 < p, q < 1
    slope = S.diff(S.exp(-a * s) + S.exp(-b * s), s)
    unique_ok = bool(slope.is_negative)
    sigma_val = S.solve(S.Eq(sig - 1 - lam, 1), sig)[0]
    ok = cond_ok and root_ok and unique_ok and sigma_val == 2 + lam
    return Derivation(
        "sigma-1d-derivation",
        "V, Eqs. (lbe-1d), (sigma-1d)",
        "f ~ v^-sigma solves Eq. (lbe-1d) iff p^(sigma-1-lam) + q^(sigma-1-lam) = 1; with "
        "p + q = 1, sigma = 2 + lam.",
        f"Substituting v^-sigma in Eq. (lbe-1d) leaves v^(lam-sigma) [{condition}]; s = 1 "
        f"solves p^s + q^s = 1 when q = 1 - p, and d/ds (p^s + q^s) = {slope} < 0 makes it the "
        f"only root, so sigma = {sigma_val}.",
        _status(ok),
        "sympy proof",
        note="Uniqueness needs 0 < p < 1; at p = 0 (r = 1) every s > 0 solves 0^s + 1 = 1.",
    )


def _beta_fn(x, y):
    S = _sympy()
    return S.gamma(x) * S.gamma(y) / S.gamma(x + y)


def _quadrature_vs_main() -> tuple[mpmath.mpf, list[str]]:
    """Independent numerical check: quadrature of Eq. (root) against the 2F1 form, 50 digits."""
    from ..core.precision import to_mpf
    from .exponent import root_function, root_function_quad

    rng = random.Random(20261213)
    worst = mpmath.mpf(0)
    points = []
    for _ in range(6):
        dd = Fraction(rng.randint(11, 60), 10)
        ll = Fraction(rng.randint(0, 10), 10)
        rr = Fraction(rng.randint(0, 95), 100)
        ss = Fraction(rng.randint(0, 300), 100)
        sg = dd + ll + ss
        with mpmath.workdps(60):
            one = root_function(to_mpf(sg), dd, ll, rr, digits=50)
            two = root_function_quad(to_mpf(sg), dd, ll, rr, digits=50)
            worst = max(worst, abs(one - two) / max(abs(one), mpmath.mpf(10) ** -40))
        points.append(f"(d, lam, r, sigma) = ({dd}, {ll}, {rr}, {sg})")
    return worst, points


@_derivation("main-reduction")
def _main_reduction() -> Derivation:
    S = _sympy()
    a, b = S.symbols("a b", positive=True)
    x = S.Symbol("x", positive=True)
    # sympy's Meijer-G definite integration (what integrate runs after its indefinite
    # attempts, which took 30-60 s here); it returns the convergence condition, True for a, b > 0
    from sympy.integrals.meijerint import meijerint_definite

    beta_int, converges = meijerint_definite(x ** (a - 1) * (1 - x) ** (b - 1), x, 0, 1)
    beta_ok = converges == S.true and (
        S.simplify(S.gammasimp(S.hyperexpand(beta_int)) - _beta_fn(a, b)) == 0
    )
    # Euler's integral, term by term: (1 - z mu)^(s/2) = sum_k binom(s/2, k) (-z mu)^k.
    k = S.Symbol("k", integer=True, nonnegative=True)
    s, c = S.symbols("s c", positive=True)
    coeff_ok = (
        S.gammasimp(
            (_beta_fn(b + k, c - b) / _beta_fn(b, c - b) - S.rf(b, k) / S.rf(c, k)).rewrite(S.gamma)
        )
        == 0
    )
    binom_ok = (
        S.simplify(
            S.gammasimp(
                S.expand_func(S.binomial(s / 2, k) * (-1) ** k - S.rf(-s / 2, k) / S.factorial(k))
            )
        )
        == 0
    )
    # Assemble: C [(1-p)^s B((lam+s+1)/2, (d-1)/2) + B((lam+1)/2, (d-1)/2) (2F1 - 1)] = 0.
    d, lam, sig = S.symbols("d lambda sigma", positive=True)
    s_val = sig - d - lam
    ratio = _beta_fn((lam + s_val + 1) / 2, (d - 1) / 2) / _beta_fn((lam + 1) / 2, (d - 1) / 2)
    printed = (S.gamma((sig - d + 1) / 2) * S.gamma((d + lam) / 2)) / (
        S.gamma(sig / 2) * S.gamma((lam + 1) / 2)
    )  # Eq. (main), right-hand side
    assemble_ok = S.simplify(S.gammasimp(ratio - printed)) == 0
    worst, points = _quadrature_vs_main()
    check_ok = worst < mpmath.mpf(10) ** -45
    ok = beta_ok and coeff_ok and binom_ok and assemble_ok and check_ok
    return Derivation(
        "main-reduction",
        "V, Eqs. (g), (root), (main)",
        "The angular average of Eq. (root) equals the 2F1 form of Eq. (main).",
        "Beta integral for the alpha and constant terms (sympy, Meijer-G definite integration); "
        "Euler's integral for "
        "the beta term, term by term: B(b+k, c-b)/B(b, c-b) = (b)_k/(c)_k and binom(s/2, k)(-1)^k "
        "= (-s/2)_k/k!, so C int mu^(b-1)(1-mu)^(c-b-1)(1-z mu)^(s/2) = 2F1(-s/2, b; c; z) with "
        "b = (lam+1)/2, c = (d+lam)/2, z = 1-p^2; the Beta ratio equals the printed Gamma "
        f"ratio with s = sigma-d-lam. Quadrature vs 2F1 at 50 digits: worst relative gap "
        f"{mpmath.nstr(worst, 3)} at 6 random points.",
        _status(ok),
        "sympy proof; checked to 50 digits",
        note="Term-by-term integration needs |z| < 1, i.e. p > 0 (r < 1); d > 1 for the Beta "
        "integrals to converge.",
        evidence=points,
    )


@_derivation("bounds-derivation")
def _bounds() -> Derivation:
    signs = prove("ms-signs")
    ok = signs.status == "proved"
    return Derivation(
        "bounds-derivation",
        "V",
        "d + 1 + lam <= sigma <= d + 2 + lam.",
        "G(s) = <M_s mu^(lam/2)> with s = sigma - d - lam is an average of M_s against a "
        "positive weight; by the proved signs G > 0 on (0, 1] and G < 0 on [2, oo) for d > 1 and "
        "0 < p (the equality set of M_s has measure zero). M_s is convex in s, so G is, and a "
        "convex function that is positive at 1 and negative at 2 and stays negative beyond has "
        "exactly one zero, inside (1, 2). Hence d + 1 + lam < sigma < d + 2 + lam for d > 1 and "
        "0 <= r < 1; at d = 1 (mu = 1) the lower bound is attained, sigma = 2 + lam.",
        _status(ok),
        "sympy proof",
        note="The bounds are strict for d > 1 and r < 1; the lower one is attained at d = 1, the "
        "upper one only in the limit r -> 1.",
    )


@_derivation("kappa-closed-form")
def _kappa() -> Derivation:
    S = _sympy()
    d, lam, p, s = S.symbols("d lambda p s", positive=True)
    b, c = (lam + 1) / 2, (d + lam) / 2
    B0 = _beta_fn(b, (d - 1) / 2)
    F = (1 - p) ** s * _beta_fn((lam + s + 1) / 2, (d - 1) / 2) + B0 * (
        S.hyper([-s / 2, b], [c], 1 - p**2) - 1
    )  # Eq. (main) times its denominators
    Fp = S.diff(F, p).subs(p, 0).subs(s, 2)  # 2F1' at z = 1 is finite for d > 1
    gauss = S.gamma(c) * S.gamma(c - b + s / 2) / (S.gamma(c + s / 2) * S.gamma(c - b))
    F0 = _beta_fn((lam + s + 1) / 2, (d - 1) / 2) + B0 * (gauss - 1)  # p = 0, Gauss's sum
    root_ok = S.simplify(S.expand_func(S.gammasimp(F0.subs(s, 2)))) == 0
    Fs = S.diff(F0, s).subs(s, 2)
    # sigma = d + 2 + lam + (ds/dp) p with ds/dp = -F_p/F_s and p = (1 - r)/2.
    kappa = S.simplify(S.gammasimp((Fp / Fs) / 2))
    psi = lambda x: S.polygamma(0, x)  # noqa: E731
    closed = (
        2
        * (lam + 1)
        / (
            (lam + 1) * (psi(c + 1) - psi((lam + 3) / 2))
            + (d - 1) * (psi(c + 1) - psi((d + 1) / 2))
        )
    )
    same = S.simplify(S.expand_func(kappa / closed)) == 1
    from .exponent import quasi_elastic_kappa

    numeric = []
    for dd, ll in ((2, 0), (3, 1), (Fraction(5, 2), Fraction(1, 2))):
        value = S.N(closed.subs({d: S.Rational(dd), lam: S.Rational(ll)}), 40)
        module = quasi_elastic_kappa(dd, ll, digits=35)
        with mpmath.workdps(40):
            numeric.append(abs(mpmath.mpf(str(value)) - module) < mpmath.mpf(10) ** -33)
    ok = root_ok and same and all(numeric)
    return Derivation(
        "kappa-closed-form",
        "V (quasi-elastic limit)",
        "sigma -> d + 2 + lam as r -> 1.",
        "Expanding Eq. (main) about (s, p) = (2, 0): F(2, 0) = 0 by Gauss's sum, "
        "sigma = d + 2 + lam - kappa (1 - r) + O((1-r)^2) with kappa = "
        f"{closed}; sympy's derivation and this closed form agree identically, and equal the "
        "exponent module's kappa to 33 digits at three points.",
        _status(ok),
        "sympy proof",
        note="The expansion needs d > 1 (the derivative of 2F1 at z = 1 diverges at d = 1, "
        "and kappa grows like 1/(d - 1)).",
    )


# -------------------------------------------------------------- Sec. VI -----
@_derivation("energy-balance")
def _energy_balance() -> Derivation:
    S = _sympy()
    v, V, v0, d, lam, sig = S.symbols("v V v_0 d lambda sigma", positive=True)
    # Eq. (dissipation): int^V v^(d+1+lam) v0^-d (v/v0)^-sigma dv, upper limit dominates.
    integrand = v ** (d + 1 + lam) * v0 ** (-d) * (v / v0) ** (-sig)
    expo = d + 2 + lam - sig
    antider = S.powsimp(S.expand_power_base(v**expo * v0 ** (sig - d) / expo, force=True))
    diss_ok = S.simplify(S.diff(antider, v) - integrand) == 0
    printed_gamma = V ** (lam + 2) * (V / v0) ** (d - sig)
    diss_form_ok = S.simplify(S.powsimp(antider.subs(v, V) * expo - printed_gamma, force=True)) == 0
    # Logarithms: x = ln V, y = ln v0, g = ln gamma.  Eq. (bal): g = lam x + (d - sigma)(x - y).
    x, y, g = S.symbols("x y g", real=True)
    bal = S.Eq(g, lam * x + (d - sig) * (x - y))
    finite = S.solve([bal, S.Eq((d + 2 - sig) * x + (sig - d) * y, 0)], [x, y], dict=True)[0]
    infinite = S.solve([bal.subs(y, 0)], [x], dict=True)[0]
    V_exp = S.factor(S.simplify(finite[x] / g))
    v0_exp = S.factor(S.simplify(finite[y] / g))
    V_exp_inf = S.factor(S.simplify(infinite[x] / g))
    printed = (
        -1 / (2 - lam),
        (d + 2 - sig) / ((sig - d) * (2 - lam)),
        -1 / (sig - d - lam),
    )
    ok_exp = all(
        S.simplify(a - b) == 0 for a, b in zip((V_exp, v0_exp, V_exp_inf), printed, strict=True)
    )
    # The paper's numbers: d = 1, lam = 0, gamma = 1e-4 (sigma = 2); d = 2, lam = 1, gamma = 1e-2.
    from .exponent import sigma as sigma_fn

    s2 = sigma_fn(2, 1, 0, digits=15)
    V1 = 1e-4 ** float(printed[0].subs(lam, 0))
    v01 = 1e-4 ** float(printed[1].subs({d: 1, lam: 0, sig: 2}))
    V2 = 1e-2 ** float(-1 / (s2 - 3))
    ok = diss_ok and diss_form_ok and ok_exp
    return Derivation(
        "energy-balance",
        "VI, Eqs. (dissipation), (bal)",
        "With <v^2> ~ 1: for sigma < d + 2, V ~ gamma^(-1/(2-lam)) and v0 ~ "
        "gamma^((d+2-sigma)/((sigma-d)(2-lam))); for sigma > d + 2, V ~ "
        "gamma^(-1/(sigma-d-lam)). d = 1, lam = 0, gamma = 1e-4: V ~ 1e2, v0 ~ 1e-2; d = 2, "
        "lam = 1, gamma = 1e-2: V ~ 50.",
        f"The dissipation integral is {antider} (upper limit dominates since sigma < d + 2 + lam), "
        f"i.e. V^(lam+2)(V/v0)^(d-sigma)/(d+2+lam-sigma). Solving Eq. (bal) with the energy "
        f"constraint in logarithms: V ~ gamma^({V_exp}), v0 ~ gamma^({v0_exp}); with v0 ~ 1: "
        f"V ~ gamma^({V_exp_inf}). Scaling estimates: V = {V1:.3g}, v0 = {v01:.3g} (d = 1, "
        f"lam = 0); V = {V2:.3g} (d = 2, lam = 1, sigma = {mpmath.nstr(s2, 6)}).",
        _status(ok),
        "sympy proof",
        note="These are scaling relations with O(1) prefactors; the paper's 'V ~ 50' matches the "
        f"estimate {V2:.3g} to that accuracy.",
    )


# -------------------------------------------------------------- Sec. VII ----
@_derivation("haff-law")
def _haff() -> Derivation:
    S = _sympy()
    t = S.Symbol("t", nonnegative=True)
    c, lam, V0 = S.symbols("c lambda V_0", positive=True)
    V = S.Function("V")
    ode = S.Eq(V(t).diff(t), -c * V(t) ** (1 + lam))  # Eq. (Vhaff)
    printed = (V0**lam / (1 + c * lam * V0**lam * t)) ** (1 / lam)  # Eq. (decaysoln)
    # substitution (no dsolve): a solution of the ODE with V(0) = V_0 is the solution,
    # the right side being Lipschitz in V for V > 0 (Picard-Lindeloef)
    ode_ok = S.checkodesol(ode, S.Eq(V(t), printed))[0]
    ic_ok = S.simplify(printed.subs(t, 0) - V0) == 0
    limit0 = S.limit(printed, lam, 0)
    limit_ok = S.simplify(limit0 - V0 * S.exp(-c * t)) == 0
    late = S.limit(printed * t ** (1 / lam), t, S.oo)
    late_ok = S.simplify(S.log(late) - S.log((c * lam) ** (-1 / lam))) == 0
    # Eq. (dedt): V^(d+1-sigma) dV/dt ~ -V^(d+2+lam-sigma)  =>  dV/dt ~ -V^(1+lam).
    d, sig, Vs = S.symbols("d sigma V", positive=True)
    rate = S.powsimp(Vs ** (d + 2 + lam - sig) / Vs ** (d + 1 - sig), force=True)
    dedt_ok = S.simplify(rate - Vs ** (1 + lam)) == 0
    ok = ode_ok and ic_ok and limit_ok and dedt_ok and late_ok
    return Derivation(
        "haff-law",
        "VII, Eqs. (dedt), (Vhaff), (decaysoln)",
        "dV/dt = -c V^(1+lam), solved by V(t) = [V(0)^lam / (1 + c lam V(0)^lam t)]^(1/lam).",
        "Eq. (dedt) with the dissipation rate gives dV/dt ~ -V^(1+lam); Eq. (decaysoln) "
        "satisfies the ODE (sympy checkodesol) and V(0) = V_0, so it is the solution (the "
        "right side is Lipschitz in V for V > 0). "
        f"As lam -> 0 it tends to {limit0} (exponential decay of Maxwell molecules); at late "
        "times V ~ (c lam)^(-1/lam) t^(-1/lam), whatever V(0) (Haff's law, Eq. (haff)).",
        _status(ok),
        "sympy proof",
    )


@_derivation("cutoff-normalisation")
def _cutoff_normalisation() -> Derivation:
    S = _sympy()
    x, u, p, c, lam = S.symbols("x u p c lambda", positive=True)
    f = S.Function("phi")
    scaled = S.Integral(f(x / p), (x, 0, S.oo)).transform(x, (p * u, u))
    scale_ok = S.simplify(scaled.function - p * f(u)) == 0
    # Integrate Eq. (scaling-eq) at lam = 1 over x: c (phi(oo) - phi(0)) = (p^2 + q^2 - 1) I.
    I_x = S.Symbol("I", positive=True)  # int_0^oo phi dx
    q = 1 - p
    c_lam1 = S.solve(S.Eq(-c, (p * p + q * q - 1) * I_x), c)[0]
    lam1_ok = S.simplify(c_lam1 - (1 - p**2 - q**2) * I_x) == 0 and c_lam1.subs(
        {p: S.Rational(1, 2), I_x: 1}
    ) == S.Rational(1, 2)
    # General lam, p = q = 1/2, y = x^lam: c lam phi'(y) = phi(b y) - phi(y), b = 2^lam.
    b = 2**lam
    Iy = S.Symbol("I_y", positive=True)  # int_0^oo phi dy
    relation = S.Eq(-c * lam, (1 / b - 1) * Iy)  # integrate; int phi(b y) dy = I_y / b
    c_general = S.solve(relation, c)[0]
    with_paper_c = S.solve(relation.subs(c, 2**-lam / lam), Iy)[0]
    paper_form = (1 - 2**-lam) * Iy  # the printed relation c = (1 - 2^-lam) int phi dy
    ratio = S.simplify(c_general / paper_form)
    ok = scale_ok and lam1_ok and S.simplify(with_paper_c - 1 / (b - 1)) == 0
    return Derivation(
        "cutoff-normalisation",
        "VII",
        "c = (1 - p^2 - q^2) int phi dx, so c = 1/2 for p = q = 1/2 with int phi dx = 1; for "
        "general lam, c = lam^-1 2^-lam 'such that c = (1 - 2^-lam) int_0^oo dy phi(y)'.",
        f"int phi(x/p) dx = p int phi (sympy transform), so integrating Eq. (scaling-eq) gives "
        f"c = {c_lam1} at lam = 1 (c = 1/2 for p = q = 1/2, int phi = 1). For general lam, "
        f"integrating c lam phi'(y) = phi(b y) - phi(y) gives c = {S.simplify(c_general)}, i.e. "
        f"lam c = (1 - 2^-lam) int phi dy; the printed relation is off by the factor "
        f"{ratio} (c / printed right side). With c = 2^-lam/lam, int phi dy = "
        f"{S.simplify(with_paper_c)} = h(0).",
        _status(ok),
        "sympy proof",
        "The printed relation c = (1 - 2^-lam) int phi dy holds only for lam = 1; the correct "
        "one is lam c = (1 - 2^-lam) int phi dy (then int phi dy = 1/(2^lam - 1)). The value "
        "c = 2^-lam/lam, which turns Eq. (phix-eq) into phi'(y) = 2^lam [phi(2^lam y) - phi(y)], "
        "is right.",
        contradicts=True,
    )


@_derivation("cutoff-tail-form")
def _cutoff_tail() -> Derivation:
    S = _sympy()
    x, c, lam = S.symbols("x c lambda", positive=True)
    X = S.Function("phi")
    sol = S.dsolve(S.Eq(c * X(x).diff(x), -(x ** (lam - 1)) * X(x)))  # last term dominates
    exponent = S.simplify(S.log(sol.rhs / sol.rhs.subs(x, 0)).subs(x, x))
    C_fit = S.simplify(-exponent / x**lam)
    ok = S.simplify(C_fit - 1 / (lam * c)) == 0
    c_paper = 2**-lam / lam
    C_paper = S.simplify(C_fit.subs(c, c_paper))
    ok = ok and S.simplify(C_paper - 2**lam) == 0
    return Derivation(
        "cutoff-tail-form",
        "VII",
        "For large x, phi ~ exp(-C x^lam) with C = (lam c)^-1.",
        f"With only the loss term, c phi' = -x^(lam-1) phi has the solution {sol.rhs}: "
        f"C = {C_fit}. With c = 2^-lam/lam, C = {C_paper}, so phi ~ exp(-(2x)^lam), the pole "
        "of h at s = -2^lam.",
        _status(ok),
        "sympy proof",
    )


@_derivation("lam0-tail")
def _lam0_tail() -> Derivation:
    S = _sympy()
    x, p, c, sig = S.symbols("x p c sigma", positive=True)
    q = 1 - p
    f = x ** (-sig)
    eq = c * S.diff(f, x) - x ** (-1) * (p * f.subs(x, x / p) + q * f.subs(x, x / q) - f)
    reduced = S.expand(S.powsimp(S.expand_power_base(eq / x ** (-sig - 1), force=True), force=True))
    printed = 1 - p ** (sig + 1) - q ** (sig + 1) - c * sig
    ok = S.simplify(reduced - printed) == 0
    return Derivation(
        "lam0-tail",
        "VII",
        "At lam = 0 the tail is algebraic, phi ~ x^-sigma with c sigma = 1 - p^(sigma+1) - "
        "q^(sigma+1).",
        "Substituting x^-sigma in Eq. (scaling-eq) at lam = 0 leaves x^(-sigma-1) "
        f"[{reduced}], which vanishes iff c sigma = 1 - p^(sigma+1) - q^(sigma+1).",
        _status(ok),
        "sympy proof",
        note="(1 - p^(s+1) - q^(s+1))/s decreases from -(p ln p + q ln q) to 0, so a root "
        "exists iff 0 < c < -(p ln p + q ln q); asymptotics.lam0_tail_exponent solves it. "
        "At lam = 0 the equation is scale invariant, so c is not fixed by normalising V.",
    )
