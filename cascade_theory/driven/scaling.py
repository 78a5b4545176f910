"""Sec. VI scaling of the driven gas: how V and v0 follow the injection rate gamma.

At constant energy the balance of Eq. (bal),
``gamma ~ V^(lam + d - sigma) v0^(sigma - d)``, together with the energy
budget fixes the exponents of ``V ~ gamma^a`` and ``v0 ~ gamma^b``; which
budget applies depends on the sign of ``sigma - d - 2`` (whether the tail
or the core holds the energy).
"""

from __future__ import annotations

__all__ = ["scaling_exponents"]


def scaling_exponents(d: float, lam: float, sigma: float) -> dict:
    """Sec. VI: exponents of V and v0 in gamma (constant energy), by the sign of sigma - d - 2.

    For ``sigma < d + 2`` the core holds the energy:
    ``V ~ gamma^(-1/(2 - lam))`` and ``v0 ~ gamma^((d + 2 - sigma)/((sigma - d)(2 - lam)))``;
    otherwise the tail does: ``V ~ gamma^(-1/(sigma - d - lam))`` and ``v0`` constant.

    Examples
    --------
    >>> scaling_exponents(1, 0.0, 2.0)  # 1D Maxwell molecules: sigma = 2
    {'V': -0.5, 'v0': 0.5}
    >>> scaling_exponents(2, 1.0, 4.5)
    {'V': -0.6666666666666666, 'v0': 0.0}
    """
    if sigma < d + 2:
        return {"V": -1 / (2 - lam), "v0": (d + 2 - sigma) / ((sigma - d) * (2 - lam))}
    return {"V": -1 / (sigma - d - lam), "v0": 0.0}
