"""The Python API: run and load benchmarks, and run a pair on frames as they arrive.

Exposed as ``ttcbench.run``, ``ttcbench.load_run``, ``ttcbench.Run``, ``ttcbench.Pipeline``
and ``ttcbench.Forecast`` (loaded when first used, so that ``import ttcbench`` stays light for
plugins).
"""

from ttcbench._use.pipeline import Forecast, Pipeline
from ttcbench._use.runs import Run, load_run, run

__all__ = ["Forecast", "Pipeline", "Run", "load_run", "run"]
