"""The plugin contract as code: what a segmenter, size model or source may return.

The runner calls these checks on every plugin output at the boundary, and the conformance kit
(:mod:`ttcbench.testing`) calls the same functions, so the two cannot disagree. Each check
returns the validated object or raises :class:`~ttcbench.PluginContractError` naming the
plugin and what was expected.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from ttcbench._api.values import Detection, Estimate, GroundTruth
from ttcbench.errors import ParamError, PluginContractError

__all__ = ["build_plugin", "check_decision", "check_detection", "check_estimate",
           "check_ground_truth", "is_number"]

T = TypeVar("T")


def is_number(value: object) -> bool:
    """A real number (int, float or numpy scalar), not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


def check_detection(det: object, name: str) -> Detection | None:
    """A segmenter's output: None, or a Detection with finite numbers and size > 0."""
    if det is None:
        return None
    if not isinstance(det, Detection):
        raise PluginContractError(f"segmenter '{name}' returned {type(det).__name__}, "
                                  "expected ttcbench.Detection or None")
    values = (det.size, det.area, *det.bbox)
    if not all(is_number(v) and math.isfinite(v) for v in values) or len(det.bbox) != 4:
        raise PluginContractError(f"segmenter '{name}' returned a detection with a non-finite "
                                  f"or non-numeric field: {det}")
    if det.size <= 0 or det.area < 0:
        raise PluginContractError(f"segmenter '{name}' returned size {det.size} and area "
                                  f"{det.area}; expected size > 0 and area >= 0, or None")
    if not isinstance(det.touches_border, (bool, np.bool_)):
        raise PluginContractError(f"segmenter '{name}' returned touches_border="
                                  f"{det.touches_border!r}; expected a bool")
    return det


def check_decision(decision: object, where: str, frame: int) -> bool:
    """A policy's decision on one frame: a bool (numpy's too), else a contract error.

    ``where`` names the policy (and, in a run, the cell) for the message.
    """
    if not isinstance(decision, (bool, np.bool_)):
        raise PluginContractError(f"{where} returned {decision!r} on frame {frame}; expected "
                                  "a bool (warn or not)")
    return bool(decision)


def check_estimate(est: object, name: str) -> Estimate:
    """A size model's output: an Estimate of numbers, TTC and contact never negative."""
    if not isinstance(est, Estimate):
        raise PluginContractError(f"model '{name}' returned {type(est).__name__}, "
                                  "expected ttcbench.Estimate")
    fields: dict[str, Any] = {"size": est.size, "size_rate": est.size_rate,
                              "ttc_frames": est.ttc_frames}
    if est.contact_in is not None:
        fields["contact_in"] = est.contact_in
    for key, value in {**fields, **{f"extra[{k!r}]": v for k, v in est.extra.items()}}.items():
        if not is_number(value):
            raise PluginContractError(f"model '{name}' returned {key}={value!r}; "
                                      "expected a number")
    if est.ttc_frames < 0:
        raise PluginContractError(f"model '{name}' returned a negative TTC "
                                  f"({est.ttc_frames}); use inf for 'not approaching'")
    if est.contact_in is not None and est.contact_in < 0:
        raise PluginContractError(f"model '{name}' returned a negative contact_in "
                                  f"({est.contact_in}); use inf for 'no contact'")
    if not (is_number(est.size_accel)):
        raise PluginContractError(f"model '{name}' returned size_accel={est.size_accel!r}; "
                                  "expected a number (nan when not estimated)")
    if est.ttc_interval is not None or est.contact_interval is not None:
        if not (is_number(est.level) and 0 < est.level < 1):
            raise PluginContractError(f"model '{name}' returned level={est.level!r}; "
                                      "expected the intervals' coverage in (0, 1)")
        _check_interval(est.ttc_interval, est.ttc_frames, "ttc", name)
        _check_interval(est.contact_interval, est.contact_in, "contact", name)
    return est


#: relative slack of "the interval contains the point estimate" (rounding of 1/r)
_SLACK = 1e-6


def _check_interval(interval: object, point: float | None, what: str, name: str) -> None:
    """An interval: None, or (lo, hi) with 0 <= lo <= hi, containing a finite point estimate."""
    if interval is None:
        return
    if not (isinstance(interval, tuple) and len(interval) == 2
            and all(is_number(v) for v in interval)):
        raise PluginContractError(f"model '{name}' returned {what}_interval={interval!r}; "
                                  "expected a tuple (lo, hi) of numbers or None")
    lo, hi = float(interval[0]), float(interval[1])
    if math.isnan(lo) or math.isnan(hi) or lo < 0 or lo > hi:
        raise PluginContractError(f"model '{name}' returned {what}_interval=({lo}, {hi}); "
                                  "expected 0 <= lo <= hi (hi = inf: 'never' is possible)")
    if point is None or math.isnan(point):
        return
    slack = _SLACK * max(abs(point), 1.0) if math.isfinite(point) else 0.0
    if not (lo - slack <= point <= hi + slack):
        raise PluginContractError(f"model '{name}' returned {what}_interval=({lo:g}, {hi:g}) "
                                  f"that does not contain its estimate {point:g}")


def check_ground_truth(gt: object, n_frames: int, name: str) -> GroundTruth | None:
    """A source's ground truth: None, or a GroundTruth with one row per frame."""
    if gt is None:
        return None
    if not isinstance(gt, GroundTruth):
        raise PluginContractError(f"source '{name}' returned ground truth of type "
                                  f"{type(gt).__name__}, expected ttcbench.GroundTruth or None")
    if len(gt) != n_frames:
        raise PluginContractError(f"source '{name}' has {n_frames} frames but ground truth "
                                  f"for {len(gt)}")
    ttc = np.asarray(gt.ttc_frames, float)
    if np.any(ttc[np.isfinite(ttc)] < 0):
        raise PluginContractError(f"source '{name}' gives a negative true TTC; "
                                  "expected >= 0 or blank (not approaching)")
    return gt


def build_plugin(build: Callable[[], T], kind: str, name: str) -> T:
    """Construct a plugin, turning a ``ValueError`` from its own checks into a ParamError.

    The contract: a plugin rejects bad parameters at construction with
    :class:`~ttcbench.ParamError` (or ``ValueError``, which is reported the same way: exit 2,
    naming the plugin).
    """
    try:
        return build()
    except ParamError:
        raise
    except ValueError as exc:
        raise ParamError(f"{kind} '{name}': {exc}") from None
