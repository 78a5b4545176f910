"""The freely cooling state (Sec. VII): the scaling function phi and its cut-off.

* :mod:`.cutoff`: phi(x) in 1D, its coefficients a_n (Eq. (an-g)) and 1 - phi,
  however much cancellation hides;
* :mod:`.cutoff_d`: the cut-off equation in any d (phi_d), verified by its residual;
* :mod:`.asymptotics`: the asymptotic methods (large n, small x) with error bounds.
"""

__all__: list[str] = []
