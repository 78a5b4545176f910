"""The driven steady state (Secs. IV-VI): the tail exponent sigma(d, lam, r).

* :mod:`.exponent`: the solver of Eq. (main) to any precision, the certified
  enclosure (Arb), Sec. V's bounds and the quasi-elastic limit;
* :mod:`.symbolic`: sympy proofs (the stretching-parameter inequalities, the signs
  of M_s, sigma = 2 + lam in 1D, the reductions) and Arb-certified signs;
* :mod:`.scaling`: Sec. VI's exponents of V and v0 in the injection rate gamma;
* :mod:`.sweep`: grids of sigma over ``(d, lam, r)`` on any executor.
"""

__all__: list[str] = []
