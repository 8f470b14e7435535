"""ttcbench: benchmark time-to-contact estimators for a mobile robot's single camera.

Per frame, a :class:`Segmenter` finds the obstacle and measures its apparent size; a
:class:`SizeModel` filters the size over time and forecasts in how many frames the robot will
collide; a :class:`Source` provides the frames, camera and ground truth. All three are plugins
registered through the ``ttcbench`` entry-point group, one hook per kind
(``ttcbench_segmenters``, ``ttcbench_size_models``, ``ttcbench_sources``).

The stable API for plugin authors is this module's ``__all__`` plus the public modules
:mod:`ttcbench.geometry` (pinhole relations and the inverse-size estimate),
:mod:`ttcbench.intervals`, :mod:`ttcbench.startup` (a forecast from the first
measurements), :mod:`ttcbench.timing`, :mod:`ttcbench.truth`,
:mod:`ttcbench.testing` (the conformance kit), :mod:`ttcbench.bench` (bench items) and
:mod:`ttcbench.errors`. Everything in a module or package whose name starts with ``_`` is
internal. :func:`tunable` declares a parameter's search space for ``ttcbench tune``.

For users of the benchmark (docs: "Use it on a robot"): :func:`run` runs a config or a
shipped suite, :func:`load_run` reads a finished run (its board as typed rows, its tables as
pandas DataFrames), and :class:`Pipeline` runs a segmenter and a size model on frames as they
arrive, giving a :class:`Forecast` per frame.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from ttcbench._api.hookspecs import hookimpl
from ttcbench._api.interfaces import Policy, Segmenter, SizeModel, SizeModelParams, Source
from ttcbench._api.params import Params
from ttcbench._api.tuning import tunable
from ttcbench._api.values import (
    Camera,
    Detection,
    Estimate,
    GroundTruth,
    Measurement,
    Target,
    usable_size,
)
from ttcbench.errors import (
    ConfigError,
    DataError,
    ParamError,
    PluginContractError,
    PluginError,
    TTCBenchError,
)

try:
    __version__ = version("robot-ttcbench")  # the distribution's name
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

#: the Python API for users, imported on first use (PEP 562): a plugin's ``import ttcbench``
#: does not load the runner
_USE = ("Forecast", "Pipeline", "Run", "load_run", "run")


def __getattr__(name: str) -> object:
    if name in _USE:
        import importlib

        return getattr(importlib.import_module("ttcbench._use"), name)
    raise AttributeError(f"module 'ttcbench' has no attribute '{name}'")


__all__ = [
    "Camera",
    "ConfigError",
    "DataError",
    "Detection",
    "Estimate",
    "Forecast",
    "GroundTruth",
    "Measurement",
    "ParamError",
    "Params",
    "Pipeline",
    "PluginContractError",
    "PluginError",
    "Policy",
    "Run",
    "Segmenter",
    "SizeModel",
    "SizeModelParams",
    "Source",
    "TTCBenchError",
    "Target",
    "__version__",
    "hookimpl",
    "load_run",
    "run",
    "tunable",
    "usable_size",
]
