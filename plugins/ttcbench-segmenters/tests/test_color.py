import math

import numpy as np
import pytest

from ttcbench import Target
from ttcbench._sources import SyntheticSource
from ttcbench._sources.render import Renderer
from ttcbench.errors import ParamError
from ttcbench_segmenters import ColorSegmenter


@pytest.mark.parametrize("obstacle", [
    {"shape": "cylinder", "color": "red"},
    {"shape": "sphere", "color": "green", "radius_m": 0.1},
    {"shape": "box", "color": "blue", "width_m": 0.25, "height_m": 0.2},
    {"shape": "cylinder", "color": "yellow", "distance_m": 1.6},
])
def test_height_within_one_pixel_of_truth(obstacle):
    src = SyntheticSource(frames=60, obstacle=obstacle, noise={"sensor_std": 2.0})
    seg = ColorSegmenter(src.target)
    gt = src.ground_truth()
    renderer = Renderer(src.params)
    for k in (0, 30, 59):
        det = seg.segment(renderer.render(k))
        assert det is not None
        assert abs(det.size - gt.size_px[k]) <= 1.0, (k, det.size, gt.size_px[k])
        assert not det.touches_border


def test_dimension_width_and_sqrt_area():
    src = SyntheticSource(frames=2, obstacle={"shape": "box", "width_m": 0.4, "height_m": 0.2})
    frame = next(iter(src.frames()))
    h = ColorSegmenter(src.target).segment(frame)
    w = ColorSegmenter(src.target, dimension="width").segment(frame)
    a = ColorSegmenter(src.target, dimension="sqrt_area").segment(frame)
    assert w.size == pytest.approx(2 * h.size, abs=2)
    assert a.size == pytest.approx(math.sqrt(h.area))


def test_roi_restricts_search_and_nothing_found_is_none():
    frame = np.full((100, 100, 3), 200, np.uint8)
    frame[10:30, 10:30] = (30, 30, 220)  # red patch, outside the ROI below
    seg = ColorSegmenter(Target(color="red", roi=(50, 50, 50, 50)))
    assert seg.segment(frame) is None
    det = ColorSegmenter(Target(color="red")).segment(frame)
    assert det.bbox == (10, 10, 20, 20)


def test_border_flag():
    frame = np.full((100, 100, 3), 200, np.uint8)
    frame[0:40, 30:60] = (30, 30, 220)
    assert ColorSegmenter(Target(color="red")).segment(frame).touches_border


def test_explicit_ranges_and_errors():
    rng = {"ranges": [[[0, 100, 100], [10, 255, 255]]]}
    ColorSegmenter(color=rng)
    with pytest.raises(ParamError, match="no colour"):
        ColorSegmenter(Target())
    with pytest.raises(ParamError, match="unknown colour preset 'purple'"):
        ColorSegmenter(color="purple")
    with pytest.raises(ParamError, match=r"H must be in 0\.\.179"):
        ColorSegmenter(color={"ranges": [[[0, 0, 0], [200, 255, 255]]]})
