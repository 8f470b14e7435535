import csv
import math

import cv2
import numpy as np
import pytest

from ttcbench import Target
from ttcbench._sources import SyntheticSource
from ttcbench._sources.render import Renderer
from ttcbench.testing import data_dir
from ttcbench_segmenters import ContourSegmenter

CAN = data_dir() / "real" / "byu_can"


@pytest.mark.skipif(not (CAN / "gt.csv").is_file(),
                    reason=f"real spray-can sequence not found under {CAN} (set TTCBENCH_DATA)")
def test_spray_can_widths_within_3px_of_reference():
    with (CAN / "gt.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    seg = ContourSegmenter(dimension="width")
    widths = []
    for row in rows:
        det = seg.segment(cv2.imread(str(CAN / "images" / row["file"])))
        assert det is not None, row["file"]
        assert abs(det.size - float(row["width_px"])) <= 3.0, (row["file"], det.size)
        widths.append(det.size)
    # the model-free check of the README: 1/width is linear in the frame, crossing 0 near 43.2
    k = np.arange(len(widths))
    slope, icpt = np.polyfit(k, 1.0 / np.asarray(widths), 1)
    assert -icpt / slope == pytest.approx(43.2, abs=1.5)


def test_height_of_a_rendered_box_within_two_pixels():
    src = SyntheticSource(frames=40, obstacle={"shape": "box", "color": "blue",
                                               "distance_m": 1.5})
    seg = ContourSegmenter(src.target)
    gt = src.ground_truth()
    renderer = Renderer(src.params)
    errors = []
    for k in range(40):  # consecutive frames: the tracker follows the box
        det = seg.segment(renderer.render(k))
        assert det is not None
        errors.append(det.size - gt.size_px[k])
    # edges blurred against a wall and a floor of other contrasts move by up to a pixel
    assert np.max(np.abs(errors)) <= 2.0 and abs(np.mean(errors)) <= 1.0, errors


def _two_blobs():
    frame = np.full((200, 300, 3), 210, np.uint8)
    frame[80:120, 20:60] = 30  # left blob, 40 x 40
    frame[60:140, 200:260] = 30  # right blob, 60 x 80
    return frame


def test_roi_and_tracking_choose_the_region():
    frame = _two_blobs()
    assert ContourSegmenter(Target(roi=(10, 70, 60, 60))).segment(frame).bbox[0] == 20
    # an ROI far larger than any region in it frames no region: no start
    assert ContourSegmenter(Target(roi=(0, 0, 150, 200))).segment(frame) is None
    seg = ContourSegmenter()
    first = seg.segment(frame)
    assert first.bbox[0] == 200  # the largest, near the centre
    moved = np.roll(_two_blobs(), 3, axis=1)
    assert seg.segment(moved).bbox[0] == 203  # the track follows its blob
    moved[60:140, 200:263] = 210  # the tracked blob vanishes: coast, never jump to the other
    assert seg.segment(moved) is None and seg.tracker.tracking
    lost = ContourSegmenter(max_coast=2)
    lost.segment(frame)
    assert [lost.segment(moved) for _ in range(3)] == [None, None, None]
    assert lost.segment(moved).bbox[0] == 23  # after the track is dropped: re-acquired


def test_sub_pixel_width_and_light_polarity():
    frame = np.full((100, 100, 3), 40, np.uint8)
    frame[20:80, 30:61] = 220
    det = ContourSegmenter(polarity="light", dimension="width").segment(frame)
    assert det.size == pytest.approx(31.0)
    assert math.sqrt(det.area) == pytest.approx(ContourSegmenter(
        polarity="light", dimension="sqrt_area").segment(frame).size)


def test_blank_frame_gives_none():
    assert ContourSegmenter().segment(np.full((50, 50, 3), 128, np.uint8)) is None


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra.numpy import arrays  # noqa: E402

_images = st.tuples(st.integers(1, 60), st.integers(1, 60)).flatmap(
    lambda hw: arrays(np.uint8, (hw[0], hw[1], 3)))


@settings(max_examples=60, deadline=None, database=None)
@given(st.lists(_images, min_size=1, max_size=6), st.sampled_from(["adaptive", "otsu"]),
       st.sampled_from(["dark", "light"]))
def test_contour_never_raises_on_random_sequences(frames, threshold, polarity):
    seg = ContourSegmenter(threshold=threshold, polarity=polarity)
    for frame in frames:
        det = seg.segment(frame)
        if det is not None:
            assert det.size > 0 and math.isfinite(det.size)
            x, y, w, h = det.bbox
            assert x >= 0 and y >= 0 and x + w <= frame.shape[1] and y + h <= frame.shape[0]
