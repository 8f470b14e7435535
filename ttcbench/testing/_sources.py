"""Conformance checks of a source class (``check_source_*``)."""

from __future__ import annotations

import pickle
from typing import Any

import numpy as np

from ttcbench._api.contract import check_ground_truth
from ttcbench._api.interfaces import Source
from ttcbench._api.values import Camera, Target
from ttcbench.errors import PluginContractError
from ttcbench.testing._common import Check, bind, fail, registered_check

__all__ = ["check_source_fingerprint_is_stable", "check_source_frames",
           "check_source_ground_truth", "check_source_interface", "check_source_pickles",
           "source_checks"]


def _frames(src: Source) -> list[Any]:
    return list(src.frames())


def check_source_interface(cls: type[Source], *, params: dict[str, Any], base_dir: Any) -> None:
    """Camera is a Camera, target a Target, len() an int >= 1."""
    src = cls(base_dir=base_dir, **params)
    if not isinstance(src.camera, Camera):
        raise fail(cls, "interface", f"camera is {type(src.camera).__name__}, expected Camera")
    if not isinstance(src.target, Target):
        raise fail(cls, "interface", f"target is {type(src.target).__name__}, expected Target")
    if not (isinstance(len(src), int) and len(src) >= 1):
        raise fail(cls, "interface", f"len() is {len(src)!r}, expected an int >= 1")


def check_source_frames(cls: type[Source], *, params: dict[str, Any], base_dir: Any) -> None:
    """frames() streams len() frames, each a BGR uint8 array (H, W, 3) or None, twice alike."""
    src = cls(base_dir=base_dir, **params)
    it = src.frames()
    if isinstance(it, (list, tuple)):
        raise fail(cls, "frames", "frames() returned a list; it must stream (a generator)")
    first, again = list(it), _frames(src)
    if len(first) != len(src):
        raise fail(cls, "frames", f"frames() yielded {len(first)} frames, len() is {len(src)}")
    for k, f in enumerate(first):
        if f is None:
            continue
        if not (isinstance(f, np.ndarray) and f.dtype == np.uint8 and f.ndim == 3
                and f.shape[2] == 3):
            raise fail(cls, "frames", f"frame {k} is not a BGR uint8 array of shape (H, W, 3)")
        g = again[k]
        if g is None or g.shape != f.shape or not np.array_equal(f, g):
            raise fail(cls, "frames", f"frame {k} differs between two passes")


def check_source_ground_truth(cls: type[Source], *, params: dict[str, Any],
                              base_dir: Any) -> None:
    """ground_truth() is None or a GroundTruth with one row per frame, no negative TTC."""
    src = cls(base_dir=base_dir, **params)
    try:
        check_ground_truth(src.ground_truth(), len(src), cls.name)
    except PluginContractError as exc:
        raise fail(cls, "ground_truth", str(exc)) from None


def check_source_fingerprint_is_stable(cls: type[Source], *, params: dict[str, Any],
                                       base_dir: Any) -> None:
    """Two instances of the same sequence have the same fingerprint (cache keys)."""
    a = cls(base_dir=base_dir, **params).fingerprint()
    b = cls(base_dir=base_dir, **params).fingerprint()
    if a != b:
        raise fail(cls, "fingerprint_is_stable", f"{a} != {b}")


def check_source_pickles(cls: type[Source], *, params: dict[str, Any], base_dir: Any) -> None:
    """An instance pickles, and its copy gives the same frames and ground truth."""
    src = cls(base_dir=base_dir, **params)
    clone = pickle.loads(pickle.dumps(src))
    a, b = _frames(src), _frames(clone)
    if len(a) != len(b) or any((x is None) != (y is None) or (x is not None and not
                                                              np.array_equal(x, y))
                               for x, y in zip(a, b, strict=True)):
        raise fail(cls, "pickles", "an unpickled copy gives other frames")
    ga, gb = src.ground_truth(), clone.ground_truth()
    if (ga is None) != (gb is None) or (ga is not None and gb is not None and not np.array_equal(
            ga.ttc_frames, gb.ttc_frames, equal_nan=True)):
        raise fail(cls, "pickles", "an unpickled copy gives other ground truth")


_CHECKS = (check_source_interface, check_source_frames, check_source_ground_truth,
           check_source_fingerprint_is_stable, check_source_pickles)


def source_checks(cls: type[Source], *, params: dict[str, Any] | None = None,
                  base_dir: Any = ".", registered: bool = True) -> list[Check]:
    """The checks of a source class, built with ``params`` relative to ``base_dir``.

    Give parameters of a short sequence: every check reads all its frames.
    """
    funcs = ((registered_check("source"),) if registered else ()) + _CHECKS
    return bind(cls, funcs, params=params or {}, base_dir=base_dir)
