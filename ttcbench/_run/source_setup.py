"""A sequence's source, built in a child process of its own while the run is set up.

A source is third-party code that runs before any cell: its constructor (which may read a
whole drive's scans), its ``target``, ``camera`` and ``len()``. Built in the process that runs
the suite, a source that calls ``os._exit``, segfaults or hangs there would end or hang the
whole run. :func:`built_source` builds it in a forked child instead (with a time limit) and
takes the built source back by pickle (sources must pickle: the pool sends them to its
workers). Whatever way the child fails, the sequence's source is a :class:`BrokenSource`: its
cells fail with that line and the other sequences run. Bad input the source reports
(:class:`~ttcbench.DataError`) or bad parameters stay a configuration error (exit 2).
"""

from __future__ import annotations

import math
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import pydantic

from ttcbench._api.interfaces import Source
from ttcbench._api.values import Target
from ttcbench._process.isolated import IsolatedError, UnpicklableResultError, call_isolated
from ttcbench._record import TargetSpec
from ttcbench._run.broken import BrokenSource
from ttcbench.errors import ConfigError, DataError

__all__ = ["SETUP_TIMEOUT_S", "BuiltSource", "built_source", "setup_timeout"]

#: a source's set-up time limit, s: reading a long drive's scans or indexing a large bag takes
#: minutes; a source that hangs takes forever. A larger cell limit raises it.
SETUP_TIMEOUT_S = 600.0


@dataclass(frozen=True)
class BuiltSource:
    """A source as the run sees it once set up: itself, its own target, its frame rate."""

    source: Source
    target: Target
    fps: float


class _SetupFaultError(Exception):
    """The source raised in a set-up step: the cells' line and the traceback, from the child."""

    def __init__(self, line: str, original: str) -> None:
        super().__init__(line, original)
        self.line, self.original = line, original


#: what the child raises that the parent raises again as it is
_PASSES = (DataError, ConfigError, _SetupFaultError)


def setup_timeout(cell_timeout_s: float | str) -> float | None:
    """The set-up limit for a run whose cell limit is ``cell_timeout_s`` (None: no limit)."""
    if cell_timeout_s == "none":
        return None
    if isinstance(cell_timeout_s, (int, float)):
        return max(SETUP_TIMEOUT_S, float(cell_timeout_s))
    return SETUP_TIMEOUT_S


def _check_target(target: Target) -> None:
    """A source's target must be one a config could give (the record holds it as such)."""
    try:
        TargetSpec(color=target.color, roi=target.roi, detections=target.detections)
    except pydantic.ValidationError as exc:
        err = exc.errors()[0]
        field = str(err["loc"][0])
        raise TypeError(f"its {field} {getattr(target, field)!r} is none a config could give "
                        f"({err['msg']})") from None


def _build(build: Callable[[], Source]) -> BuiltSource:
    """Build and ask the source; a fault of the plugin is a :class:`_SetupFaultError`."""
    during = "construction"
    try:
        source = build()
        during = "its target"
        own = source.target
        if not isinstance(own, Target):  # read in this process: an AttributeError there
            raise TypeError(f"it returned {type(own).__name__}, not a ttcbench.Target")
        _check_target(own)
        during = "its camera"
        fps = float(source.camera.fps)
        during = "len()"
        len(source)
    except (DataError, ConfigError):
        raise
    except BaseException as exc:  # a third-party source may raise anything
        if isinstance(exc, KeyboardInterrupt):  # the user's, not the source's
            raise
        raise _SetupFaultError(f"failed while the run was set up ({during}): "
                               f"{type(exc).__name__}: {exc}",
                               "".join(traceback.format_exception(exc))) from None
    return BuiltSource(source, own, fps)


def built_source(build: Callable[[], Source], src_name: str, where: str,
                 timeout_s: float | None = SETUP_TIMEOUT_S) -> BuiltSource:
    """``build()``, source ``src_name`` of config entry ``where``, in a child process.

    A :class:`BrokenSource` stands for it when the plugin fails.

    ``timeout_s`` bounds the set-up (None: no limit). A source that does not pickle (against
    the interface's contract; the pool could not run it) is built again here, guarded
    against exceptions only, so that ``--workers 0`` still runs it.
    """
    try:
        try:
            return call_isolated(partial(_build, build), timeout_s=timeout_s,
                                 what="its set-up", passes=_PASSES)
        except UnpicklableResultError:
            return _build(build)
    except (DataError, ConfigError) as exc:
        raise ConfigError(f"{where}.{src_name}: {exc}") from None
    except _SetupFaultError as exc:
        return BuiltSource(BrokenSource(src_name, exc.line, exc.original), Target(), math.nan)
    except IsolatedError as exc:  # it exited, died or hung: no traceback to show
        return BuiltSource(BrokenSource(src_name, str(exc)), Target(), math.nan)
