import math

import cv2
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
    errors = []
    for k in range(60):  # consecutive frames: the tracker follows the obstacle
        det = seg.segment(renderer.render(k))
        assert det is not None
        errors.append(det.size - gt.size_px[k])
        # the renderer does not anti-alias: a silhouette is whole pixels, +-1 px
        assert abs(errors[-1]) <= 1.1, (k, det.size, gt.size_px[k])
        assert not det.touches_border
    assert abs(np.mean(errors)) <= 0.4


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
    # track: false keeps to the ROI; tracking searches around it (the obstacle's first box)
    assert ColorSegmenter(Target(color="red", roi=(60, 60, 40, 40)), track=False
                          ).segment(frame) is None
    # a track never starts on a region mostly outside the ROI, even within the search margin
    assert ColorSegmenter(Target(color="red", roi=(25, 25, 20, 20))).segment(frame) is None
    near = ColorSegmenter(Target(color="red", roi=(8, 8, 30, 30))).segment(frame)
    assert near is not None and near.bbox == (10, 10, 20, 20)
    det = ColorSegmenter(Target(color="red")).segment(frame)
    assert det.bbox == (10, 10, 20, 20)


def test_acquisition_keeps_to_the_roi_beside_a_larger_region():
    # a big red region (a truck in the next lane) within the search margin, a small one (a
    # tail lamp) inside the ROI: the track starts on the small one, and stays there
    frame = np.full((120, 200, 3), 200, np.uint8)
    frame[20:100, 60:100] = (30, 30, 220)  # within the search margin of the ROI
    frame[50:60, 110:120] = (30, 30, 220)
    seg = ColorSegmenter(Target(color="red", roi=(106, 46, 18, 18)))
    for _ in range(5):
        det = seg.segment(frame)
        assert det is not None and det.bbox == (110, 50, 10, 10)


def test_lamp_pair_spans_the_obstacle_and_measures_the_separation():
    # a grey car's rear (the ROI) with two red lamps: auto picks the pair; the size is the
    # lamps' centroid distance, the box the ROI's shape at the pair's scale
    def frame_at(scale: float) -> np.ndarray:
        img = np.full((200, 300, 3), 120, np.uint8)
        cx, cy, half, lamp = 150, 100, 40 * scale, round(6 * scale)
        for x in (cx - half, cx + half):
            img[int(cy - lamp): int(cy + lamp), int(x - lamp): int(x + lamp)] = (30, 30, 220)
        return img

    roi = (100, 70, 100, 60)
    seg = ColorSegmenter(Target(color="red", roi=roi))
    sizes = []
    for k in range(6):
        scale = 1.0 + 0.03 * k
        det = seg.segment(frame_at(scale))
        assert det is not None
        sizes.append(det.size)
        x, _, w, h = det.bbox
        assert w / h == pytest.approx(100 / 60, rel=0.05)
        assert x + w / 2 == pytest.approx(150, abs=1.5)
    assert seg.extent() == "width"
    assert np.allclose(np.array(sizes) / sizes[0], 1.0 + 0.03 * np.arange(6), atol=0.02)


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


def _lamps(gap: int) -> np.ndarray:
    frame = np.full((120, 200, 3), 110, np.uint8)  # a grey car body on grey
    frame[40:80, 40:160] = (95, 95, 95)
    frame[50:60, 50:50 + 20] = (30, 30, 220)  # two red tail lamps
    frame[50:60, 50 + 20 + gap:50 + 40 + gap] = (30, 30, 220)
    return frame


def test_union_spans_two_tail_lamps_and_largest_keeps_one():
    frame = _lamps(gap=60)
    target = Target(color="red")
    union = ColorSegmenter(target, regions="union", dimension="width").segment(frame)
    one = ColorSegmenter(target, regions="largest", dimension="width").segment(frame)
    assert union.size == pytest.approx(100, abs=0.5)  # 20 + 60 + 20 px
    assert one.size == pytest.approx(20, abs=0.5)


def test_an_established_track_is_not_stolen_by_a_larger_region():
    target = Target(color="red", roi=(92, 57, 16, 16))
    seg = ColorSegmenter(target)
    for k in range(10):  # a red square near the centre, growing slowly
        frame = np.full((200, 300, 3), 180, np.uint8)
        s = 10 + k
        frame[60:60 + s, 95:95 + s] = (30, 30, 220)
        if k >= 5:  # a larger red distractor appears at the side
            frame[20:120, 200:290] = (30, 30, 220)
        det = seg.segment(frame)
        assert det is not None and det.bbox[0] < 150, (k, det)
        assert det.size == pytest.approx(s, abs=0.5)


def test_track_coasts_through_misses_and_reacquires():
    seg = ColorSegmenter(Target(color="red"), max_coast=3)
    red = np.full((100, 100, 3), 180, np.uint8)
    red[40:60, 40:60] = (30, 30, 220)
    grey = np.full((100, 100, 3), 180, np.uint8)
    assert seg.segment(red) is not None
    assert all(seg.segment(grey) is None for _ in range(5))  # lost after 3 misses
    assert not seg.tracker.tracking
    assert seg.segment(red) is not None  # found again in the whole image


def test_roi_edge_is_not_the_image_border():
    frame = np.full((100, 100, 3), 180, np.uint8)
    frame[20:60, 20:60] = (30, 30, 220)
    det = ColorSegmenter(Target(color="red", roi=(30, 30, 20, 20)), track=False).segment(frame)
    assert det is not None and not det.touches_border


def test_a_lamp_in_pieces_is_one_lamp_of_the_pair():
    from ttcbench_segmenters.lamps import lamp_pairs

    img = np.full((120, 240, 3), 120, np.uint8)
    img[50:62, 40:52] = (30, 30, 220)  # the left lamp, whole
    img[50:55, 180:192] = (30, 30, 220)  # the right lamp, split by a bright line
    img[57:62, 180:192] = (30, 30, 220)
    mask = ColorSegmenter(Target(color="red"), open_px=0, close_px=0)._mask(img)
    n, _, stats, cents = cv2.connectedComponentsWithStats(mask, connectivity=8)
    pairs = lamp_pairs(stats[1:n], cents[1:n], (0, 0))
    assert len(pairs) == 1
    assert pairs[0].separation == pytest.approx(140.0, abs=0.6)
