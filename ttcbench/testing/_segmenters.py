"""Conformance checks of a segmenter class (``check_segmenter_*``)."""

from __future__ import annotations

import pickle
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.contract import check_detection
from ttcbench._api.interfaces import Segmenter
from ttcbench._api.values import Detection, Target
from ttcbench.errors import PluginContractError
from ttcbench.testing._common import Check, bind, fail, registered_check

__all__ = ["check_segmenter_builds_from_params", "check_segmenter_deterministic",
           "check_segmenter_odd_images", "check_segmenter_pickles",
           "check_segmenter_size_on_rendered_frame", "odd_images", "rendered_frame",
           "segmenter_checks"]


def rendered_frame(color: str = "red",
                   shape: str = "cylinder") -> tuple[NDArray[np.uint8], float]:
    """The kit's rendered frame of a ``shape`` of ``color`` 1.5 m away, and its true height."""
    from ttcbench._sources.render import Renderer
    from ttcbench._sources.scene import SceneParams

    scene = SceneParams(frames=2, obstacle={"shape": shape, "color": color, "distance_m": 1.5},
                        noise={"sensor_std": 2.0})
    return Renderer(scene).render(0), float(scene.ground_truth().size_px[0])


def odd_images() -> list[NDArray[np.uint8]]:
    """Frames no segmenter may raise on: black, white, noise, 1x1, 3x2, 2000x1500."""
    rng = np.random.default_rng(1)
    return [np.zeros((480, 640, 3), np.uint8), np.full((480, 640, 3), 255, np.uint8),
            rng.integers(0, 256, (480, 640, 3), dtype=np.uint8),
            np.zeros((1, 1, 3), np.uint8), rng.integers(0, 256, (3, 2, 3), dtype=np.uint8),
            rng.integers(0, 256, (1500, 2000, 3), dtype=np.uint8)]


def _segment(seg: Segmenter, frame: NDArray[np.uint8], cls: type, check: str) -> Detection | None:
    try:
        return check_detection(seg.segment(frame), cls.name)  # type: ignore[attr-defined]
    except PluginContractError as exc:  # the runner's own contract check
        raise fail(cls, check, str(exc)) from None


def check_segmenter_builds_from_params(cls: type[Segmenter], *, params: dict[str, Any],
                                       target: Target, shape: str) -> None:
    """Builds from ``{}`` and from ``params``; ``get_params()`` rebuilds the same."""
    for p in ({}, params):
        obj = cls(target, **p)
        if cls(target, **obj.get_params()).get_params() != obj.get_params():
            raise fail(cls, "builds_from_params", "get_params() does not round-trip")


def check_segmenter_size_on_rendered_frame(cls: type[Segmenter], *, params: dict[str, Any],
                                           target: Target, shape: str) -> None:
    """A rendered obstacle's height is measured within 1 px by the default segmenter."""
    frame, truth = rendered_frame(str(target.color), shape)
    det = _segment(cls(target), frame, cls, "size_on_rendered_frame")
    if det is None:
        raise fail(cls, "size_on_rendered_frame", "segment() found nothing")
    if abs(det.size - truth) > 1.0:
        raise fail(cls, "size_on_rendered_frame", f"size {det.size:.2f} px vs true {truth:.2f} px")


def check_segmenter_deterministic(cls: type[Segmenter], *, params: dict[str, Any],
                                  target: Target, shape: str) -> None:
    """Two instances give the same detection of the same frame."""
    frame, _ = rendered_frame(str(target.color), shape)
    a, b = cls(target, **params).segment(frame), cls(target, **params).segment(frame)
    if a != b:
        raise fail(cls, "deterministic", f"{a} != {b}")


def check_segmenter_odd_images(cls: type[Segmenter], *, params: dict[str, Any],
                               target: Target, shape: str) -> None:
    """Odd images (see :func:`odd_images`) give a valid detection or None, one after another."""
    seg = cls(target, **params)
    for img in odd_images():
        _segment(cls(target, **params), img, cls, "odd_images")
        _segment(seg, img, cls, "odd_images")  # and with the state of the previous ones


def check_segmenter_pickles(cls: type[Segmenter], *, params: dict[str, Any], target: Target,
                            shape: str) -> None:
    """An instance pickles after a frame and its copy segments the next one identically."""
    s = cls(target, **params)
    frame, _ = rendered_frame(str(target.color), shape)
    s.segment(frame)
    if pickle.loads(pickle.dumps(s)).segment(frame) != s.segment(frame):
        raise fail(cls, "pickles", "an unpickled copy segments differently")


_CHECKS = (check_segmenter_builds_from_params, check_segmenter_size_on_rendered_frame,
           check_segmenter_deterministic, check_segmenter_odd_images, check_segmenter_pickles)


def segmenter_checks(cls: type[Segmenter], *, params: dict[str, Any] | None = None,
                     color: str = "red", shape: str = "cylinder", target: Target | None = None,
                     registered: bool = True) -> list[Check]:
    """The checks of a segmenter class (see :func:`size_model_checks`).

    The accuracy check renders a synthetic ``shape`` of ``color`` and expects the default
    segmenter's measured height within 1 px of the true one; the segmenter is given
    ``Target(color=color)``, or ``target`` (for instance one naming a detections file).
    ``params`` are used by the build, determinism and pickle checks.
    """
    funcs = ((registered_check("segmenter"),) if registered else ()) + _CHECKS
    return bind(cls, funcs, params=params or {},
                target=target if target is not None else Target(color=color), shape=shape)
