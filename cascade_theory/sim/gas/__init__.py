"""Nonlinear DSMC of the driven granular gas (Sec. VI), compiled with numba.

The Kac-type master process of the Boltzmann equation: every pair (i, j)
collides at rate ``(1/N) <|(u_i - u_j).n|^lam>_n`` with ``n`` uniform on the
sphere, and a collision applies Eq. (rule) to both particles.  Four parts:

* :mod:`.kernels`: the compiled kernels (the speed-class majorant, the collision
  rule with masses and laws of ``r``, injection), numba only;
* :mod:`.kinetics`: what the kernel needs of a collision model (:class:`GasCollision`);
* :mod:`.state`: the particles of one run (:class:`GasState`, :func:`run_gas_until`);
* :mod:`.runner`: the ``gas`` engine of :data:`cascade_theory.sim.run.ENGINES`
  (:func:`run`: a scene in, the measured quantities out).
"""

from .kernels import ACC_AWARDED, ACC_INJECTED, ACC_INJECTIONS, CHUNK_EVENTS, apply_rule
from .kinetics import GasCollision, gas_collision, paper_model
from .runner import FIT_RULE, model_sigma, run, warm_up
from .state import GasState, plain_rejection_rate, run_gas_until

__all__ = [
    "ACC_AWARDED",
    "ACC_INJECTED",
    "ACC_INJECTIONS",
    "CHUNK_EVENTS",
    "FIT_RULE",
    "GasCollision",
    "GasState",
    "apply_rule",
    "gas_collision",
    "model_sigma",
    "paper_model",
    "plain_rejection_rate",
    "run",
    "run_gas_until",
    "warm_up",
]
