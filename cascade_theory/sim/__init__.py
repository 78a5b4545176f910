"""Reference simulations driven by scene files (Sec. VI of the paper).

Models: ``gas`` (nonlinear DSMC, :mod:`.gas`), ``cascade`` (the linear tail
process, :mod:`.cascade`); ``bins`` (1D velocity bins) is reserved for the
freely cooling states.  :func:`~cascade_theory.sim.run.simulate` runs a scene.
"""
