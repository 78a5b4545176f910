"""The shared core: what every other folder stands on.

* :mod:`.params`: validated model parameters ``(d, lam, r)``, exact input, errors that
  name the parameter;
* :mod:`.precision`: the precision discipline (guard digits, two precisions, Arb
  enclosures, outward decimal rounding);
* :mod:`.float_start`: double-precision starts and brackets for the root finders;
* :mod:`.atomic`: atomic output files (nothing half-written on error);
* :mod:`.figure_io`: where figures are drawn (Agg) and how they are saved (atomically).
"""

__all__: list[str] = []
