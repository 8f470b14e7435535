"""Conformance kit for plugins: checks that a segmenter or size model honours its contract.

In a plugin distribution's tests, one line per class runs every check as its own test::

    from ttcbench.testing import model_conformance, segmenter_conformance

    test_my_model = model_conformance(MyModel)
    test_my_segmenter = segmenter_conformance(MySegmenter)

or call :func:`check_size_model` / :func:`check_segmenter` directly (they raise
``AssertionError`` naming the check and the plugin). Needs ``pytest`` and ``hypothesis``
(``pip install ttcbench[testing]``).
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Segmenter, SizeModel
from ttcbench._api.values import Camera, Detection, Estimate, Measurement, Target

__all__ = [
    "check_segmenter",
    "check_size_model",
    "model_conformance",
    "segmenter_checks",
    "segmenter_conformance",
    "size_model_checks",
]

Check = Callable[[], None]

#: camera and scene of the model checks: a 0.3 m obstacle seen with f = 500 px at 30 fps,
#: approached from 3 m at 0.01 m per frame (TTC 300 frames at frame 0)
_CAM = Camera(focal_px=500.0, fps=30.0, width=640, height=480)
_H_M, _Z0_M, _STEP_M, _FRAMES = 0.3, 3.0, 0.01, 120


def _truth_sizes(frames: int = _FRAMES) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    z = _Z0_M - _STEP_M * np.arange(frames, dtype=np.float64)
    return np.asarray(_CAM.focal_px * _H_M / z, np.float64), np.asarray(z / _STEP_M, np.float64)


def _fail(cls: type, check: str, why: str) -> AssertionError:
    return AssertionError(f"{cls.__module__}.{cls.__qualname__} ('{cls.name}'), check "  # type: ignore[attr-defined]
                          f"'{check}': {why}")


def _valid_estimate(cls: type, check: str, est: object) -> Estimate:
    if not isinstance(est, Estimate):
        raise _fail(cls, check, f"update() returned {type(est).__name__}, expected Estimate")
    if est.ttc_frames < 0:
        raise _fail(cls, check, f"negative TTC {est.ttc_frames}")
    if est.contact_in is not None and est.contact_in < 0:
        raise _fail(cls, check, f"negative contact_in {est.contact_in}")
    return est


def _stream(model: SizeModel, sizes: Iterable[float | None], cls: type,
            check: str) -> list[Estimate]:
    out = []
    for s in sizes:
        z = None if s is None else Measurement(size=float(s))
        out.append(_valid_estimate(cls, check, model.update(z)))
    return out


def _same(a: Estimate, b: Estimate) -> bool:
    return all(x == y or (isinstance(x, float) and isinstance(y, float)
                          and math.isnan(x) and math.isnan(y))
               for x, y in zip((a.size, a.size_rate, a.ttc_frames, a.contact_in),
                               (b.size, b.size_rate, b.ttc_frames, b.contact_in), strict=True))


def size_model_checks(cls: type[SizeModel], *, params: dict[str, Any] | None = None,
                      noiseless_params: dict[str, Any] | None = None,
                      registered: bool = True) -> list[Check]:
    """The checks of a size model class, each a callable that raises on failure.

    Parameters
    ----------
    cls : type of SizeModel
        The class under test.
    params : dict, optional
        Documented non-default parameters to build it from as well as ``{}``.
    noiseless_params : dict, optional
        Parameters telling the model its measurements are exact (e.g. a tiny measurement
        noise), used by the noiseless accuracy check.
    registered : bool
        Also check that an installed entry point registers the class under its name.
    """
    params = params or {}

    builds_from_params = _round_trip_check(cls, lambda **p: cls(_CAM, **p), params)

    def interface_types() -> None:
        m = cls(_CAM)
        sizes, _ = _truth_sizes(40)
        _stream(m, sizes, cls, "interface_types")
        path = m.forecast(25)
        if not (isinstance(path, np.ndarray) and path.shape == (25,)):
            raise _fail(cls, "interface_types", f"forecast(25) returned {path!r:.80}, "
                        "expected a float array of shape (25,)")

    def deterministic() -> None:
        rng = np.random.default_rng(0)
        sizes = _truth_sizes()[0] + rng.normal(0, 1, _FRAMES)
        a = _stream(cls(_CAM, **params), sizes, cls, "deterministic")
        b = _stream(cls(_CAM, **params), sizes, cls, "deterministic")
        if not all(_same(x, y) for x, y in zip(a, b, strict=True)):
            raise _fail(cls, "deterministic", "two runs on the same input differ")

    def missing_and_non_finite() -> None:
        sizes, _ = _truth_sizes(60)
        bad: list[float | None] = [None, math.nan, math.inf, -math.inf, 0.0, -5.0, 1e300, 1e-300]
        stream = [bad[k % len(bad)] if k % 3 == 0 else s for k, s in enumerate(sizes)]
        _stream(cls(_CAM), [None] * 5 + stream, cls, "missing_and_non_finite")

    def random_streams() -> None:
        from hypothesis import given, settings
        from hypothesis import strategies as st

        size = st.one_of(st.none(), st.floats(0.5, 5000.0), st.floats(allow_nan=True))

        @settings(max_examples=40, deadline=None, database=None)
        @given(st.lists(size, min_size=1, max_size=50))
        def run(stream: list[float | None]) -> None:
            m = cls(_CAM)
            _stream(m, stream, cls, "random_streams")
            m.forecast(10)

        run()

    def noiseless_accuracy() -> None:
        sizes, ttc = _truth_sizes()
        ests = _stream(cls(_CAM, **(noiseless_params or {})), sizes, cls, "noiseless_accuracy")
        for k in range(30, _FRAMES):
            err = abs(ests[k].ttc_frames - ttc[k]) / ttc[k]
            if not err <= 0.05:
                raise _fail(cls, "noiseless_accuracy", f"frame {k}: TTC {ests[k].ttc_frames:.2f}"
                            f" vs true {ttc[k]:.2f} ({err:.1%} > 5 %)")

    def pickles() -> None:
        m = cls(_CAM, **params)
        sizes, _ = _truth_sizes(50)
        _stream(m, sizes[:30], cls, "pickles")
        clone = pickle.loads(pickle.dumps(m))
        a = _stream(m, sizes[30:], cls, "pickles")
        b = _stream(clone, sizes[30:], cls, "pickles")
        if not all(_same(x, y) for x, y in zip(a, b, strict=True)):
            raise _fail(cls, "pickles", "an unpickled copy continues differently")

    def forecast_approaching() -> None:
        m = cls(_CAM, **(noiseless_params or {}))
        sizes, ttc = _truth_sizes()
        _stream(m, sizes, cls, "forecast_approaching")
        path = np.asarray(m.forecast(int(ttc[-1] // 2)), float)
        if not (np.all(np.isfinite(path)) and np.all(np.diff(path) > 0)):
            raise _fail(cls, "forecast_approaching", "the size forecast before contact is not "
                        "finite and increasing for an approaching obstacle")

    checks: list[Check] = [builds_from_params, interface_types, deterministic,
                           missing_and_non_finite, random_streams, noiseless_accuracy, pickles,
                           forecast_approaching]
    if registered:
        checks.insert(0, _registered_check(cls, "model"))
    return _guarded(cls, checks)


def _guarded(cls: type, checks: list[Check]) -> list[Check]:
    """Turn any exception a check provokes into an AssertionError naming the check."""
    def wrap(check: Check) -> Check:
        def run() -> None:
            try:
                check()
            except AssertionError:
                raise
            except Exception as exc:
                raise _fail(cls, check.__name__, f"raised {type(exc).__name__}: {exc}") from exc

        run.__name__ = check.__name__
        return run

    return [wrap(c) for c in checks]


def _round_trip_check(cls: type, build: Callable[..., Any], params: dict[str, Any]) -> Check:
    """Builds from ``{}`` and from ``params``, and ``get_params()`` rebuilds the same."""
    def builds_from_params() -> None:
        for p in ({}, params):
            obj = build(**p)
            if build(**obj.get_params()).get_params() != obj.get_params():
                raise _fail(cls, "builds_from_params", "get_params() does not round-trip")

    return builds_from_params


def _registered_check(cls: type, kind: str) -> Check:
    def registered() -> None:
        from ttcbench._api.host import load_plugins

        info = load_plugins(strict=False).get(kind, cls.name)  # type: ignore[attr-defined]
        if info.cls is not cls:
            raise _fail(cls, "registered", f"the entry point registers {info.cls!r} instead")

    return registered


def _scene_frame(target_color: str, shape: str) -> tuple[NDArray[np.uint8], float]:
    from ttcbench._sources.render import Renderer
    from ttcbench._sources.scene import SceneParams

    scene = SceneParams(frames=2, obstacle={"shape": shape, "color": target_color,
                                            "distance_m": 1.5},
                        noise={"sensor_std": 2.0})
    return Renderer(scene).render(0), float(scene.ground_truth().size_px[0])


def segmenter_checks(cls: type[Segmenter], *, params: dict[str, Any] | None = None,
                     color: str = "red", shape: str = "cylinder",
                     registered: bool = True) -> list[Check]:
    """The checks of a segmenter class (see :func:`size_model_checks`).

    The accuracy check renders a synthetic ``shape`` of ``color`` and expects the default
    segmenter's measured height within 1 px of the true one; the segmenter is given
    ``Target(color=color)``. ``params`` are used by the build, determinism and pickle checks.
    """
    params = params or {}
    target = Target(color=color)

    builds_from_params = _round_trip_check(cls, lambda **p: cls(target, **p), params)

    def size_on_rendered_frame() -> None:
        frame, truth = _scene_frame(color, shape)
        det = cls(target).segment(frame)
        if not isinstance(det, Detection):
            raise _fail(cls, "size_on_rendered_frame", f"segment() returned {det!r:.80}")
        if abs(det.size - truth) > 1.0:
            raise _fail(cls, "size_on_rendered_frame",
                        f"size {det.size:.2f} px vs true {truth:.2f} px")

    def deterministic() -> None:
        frame, _ = _scene_frame(color, shape)
        a, b = cls(target, **params).segment(frame), cls(target, **params).segment(frame)
        if a != b:
            raise _fail(cls, "deterministic", f"{a} != {b}")

    def odd_images() -> None:
        rng = np.random.default_rng(1)
        images = [np.zeros((480, 640, 3), np.uint8), np.full((480, 640, 3), 255, np.uint8),
                  rng.integers(0, 256, (480, 640, 3), dtype=np.uint8),
                  np.zeros((1, 1, 3), np.uint8), rng.integers(0, 256, (3, 2, 3), dtype=np.uint8),
                  rng.integers(0, 256, (1500, 2000, 3), dtype=np.uint8)]
        for img in images:
            det = cls(target, **params).segment(img)
            if det is not None and not isinstance(det, Detection):
                raise _fail(cls, "odd_images", f"segment() returned {type(det).__name__}")

    def pickles() -> None:
        s = cls(target, **params)
        frame, _ = _scene_frame(color, shape)
        s.segment(frame)
        if pickle.loads(pickle.dumps(s)).segment(frame) != s.segment(frame):
            raise _fail(cls, "pickles", "an unpickled copy segments differently")

    checks: list[Check] = [builds_from_params, size_on_rendered_frame, deterministic,
                           odd_images, pickles]
    if registered:
        checks.insert(0, _registered_check(cls, "segmenter"))
    return _guarded(cls, checks)


def _run_all(checks: list[Check]) -> None:
    for check in checks:
        check()


def check_size_model(cls: type[SizeModel], **kwargs: Any) -> None:
    """Run every size-model check (keywords as in :func:`size_model_checks`)."""
    _run_all(size_model_checks(cls, **kwargs))


def check_segmenter(cls: type[Segmenter], **kwargs: Any) -> None:
    """Run every segmenter check (keywords as in :func:`segmenter_checks`)."""
    _run_all(segmenter_checks(cls, **kwargs))


def _as_test(checks: list[Check]) -> Callable[[Check], None]:
    import pytest

    @pytest.mark.parametrize("check", checks, ids=[c.__name__ for c in checks])
    def test_conformance(check: Check) -> None:
        check()

    return test_conformance


def model_conformance(cls: type[SizeModel], **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each size-model check as its own case."""
    return _as_test(size_model_checks(cls, **kwargs))


def segmenter_conformance(cls: type[Segmenter], **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each segmenter check as its own case."""
    return _as_test(segmenter_checks(cls, **kwargs))
