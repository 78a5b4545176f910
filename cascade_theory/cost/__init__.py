"""What each digit costs: the predicted run time and the benchmarks that check it.

* :mod:`.prediction`: the fitted cost laws, ``predict_seconds`` before any work, the
  calibration;
* :mod:`.bench`: ``cascade-theory bench``, the timing benchmarks per topic.
"""

__all__: list[str] = []
