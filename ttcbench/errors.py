"""Exceptions raised by ttcbench.

Every error that reaches the command line derives from :class:`TTCBenchError` and carries one
message that names what is wrong and what was expected; the CLI prints it without a traceback.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "DataError",
    "OutputError",
    "ParamError",
    "PluginContractError",
    "PluginError",
    "TTCBenchError",
]


class TTCBenchError(Exception):
    """Base of every error ttcbench reports to a user (exit status 2 on the CLI)."""

    exit_code = 2


class ConfigError(TTCBenchError):
    """A run configuration is malformed: bad YAML, unknown key, wrong type or range."""


class ParamError(ConfigError):
    """A plugin's parameters failed validation."""


class PluginError(TTCBenchError):
    """A plugin could not be found, loaded, or is registered twice."""


class PluginContractError(TTCBenchError):
    """A plugin returned something its interface forbids (wrong type, nan, negative TTC)."""


class DataError(TTCBenchError):
    """Input data (images, video, ground truth) is missing, empty or inconsistent."""


class OutputError(TTCBenchError):
    """An output failed after every cell had run: the cells are kept, the rest can be rebuilt.

    Exit status 1 (the run's work is done and on disk; one of its outputs is not).
    """

    exit_code = 1
