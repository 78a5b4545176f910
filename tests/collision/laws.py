"""Restitution laws for tests: velocity-dependent laws with a known answer."""

import mpmath
import numpy as np


class ConstantLaw:
    """r(g_n) = r0 at every speed: the paper's model written as a velocity-dependent law."""

    def __init__(self, r0: str) -> None:
        self.r0 = r0

    def r_mp(self, g):
        return mpmath.mpf(self.r0)

    def r_np(self, g):
        return np.full(np.shape(g), float(self.r0))

    def as_dict(self) -> dict:
        return {"law": "constant", "r": self.r0}
