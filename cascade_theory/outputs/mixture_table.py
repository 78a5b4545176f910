"""The certified table of binary mixtures (tables/sigma-binary-mixtures.*).

Sigma of two-species mixtures (equal radii) over ``(d, lam, r, m2/m1, x1)``,
each value correctly rounded and proved by the common certification path
(:func:`~cascade_theory.sigma_species_certified`, the mixture's Perron root in
Arb); ``cascade-theory table --binary-mixtures`` writes it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from ..collision import SpeciesMixture
from ..core.params import ParameterError, exact
from ..core.precision import decimal_nearest
from ..driven.exponent import sigma_species_certified

__all__ = ["BinaryRow", "binary_mixture_table", "render_binary_table"]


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
    :func:`~cascade_theory.sigma_species_certified`.  Species 1 has mass 1 and fraction ``x1``.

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
