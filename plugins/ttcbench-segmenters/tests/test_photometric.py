"""Direct alignment: the scale and shift of a resampled texture are recovered."""

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench_segmenters.photometric import Pyramid, align, levels_for


def _texture(seed: int, shape=(240, 320), grain: float = 4.0) -> np.ndarray:
    """Smooth random texture (a mottle with a 10-20 px grain), grey levels 60-200."""
    rng = np.random.default_rng(seed)
    noise = cv2.GaussianBlur(rng.normal(0, 1, shape).astype(np.float32), (0, 0), grain)
    noise = (noise - noise.min()) / (np.ptp(noise) + 1e-9)
    return (60 + 140 * noise).astype(np.uint8)


def _zoomed(img: np.ndarray, s: float, tx: float, ty: float, gain=1.0, offset=0.0):
    """``img`` seen after a zoom by ``s`` about the box centre and a shift (tx, ty)."""
    h, w = img.shape
    cx, cy = w / 2, h / 2
    warp = np.array([[s, 0, cx - s * cx + tx], [0, s, cy - s * cy + ty]])
    out = cv2.warpAffine(img.astype(np.float32), warp, (w, h), flags=cv2.INTER_LINEAR,
                         borderMode=cv2.BORDER_REFLECT)
    return np.clip(gain * out + offset, 0, 255).astype(np.uint8)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), s=st.floats(0.9, 1.2), tx=st.floats(-12, 12),
       ty=st.floats(-12, 12), gain=st.floats(0.8, 1.25), offset=st.floats(-20, 20))
def test_scale_shift_and_exposure_are_recovered(seed, s, tx, ty, gain, offset):
    key = _texture(seed)
    cur = _zoomed(key, s, tx, ty, gain, offset)
    box = (110.0, 80.0, 100.0, 80.0)  # centred: the zoom is about its centre
    found = align(Pyramid(key, 5), Pyramid(cur, 5), box, (1.0, 0.0, 0.0))
    assert found is not None
    assert abs(found.scale / s - 1) < 0.005
    assert abs(found.tx - tx) < 0.5 and abs(found.ty - ty) < 0.5
    assert found.ncc > 0.95 and found.scale_std < 0.005


def test_unrelated_images_give_a_poor_correlation_or_nothing():
    found = align(Pyramid(_texture(1), 5), Pyramid(_texture(2), 5), (110.0, 80.0, 100.0, 80.0),
                  (1.0, 0.0, 0.0))
    assert found is None or found.ncc < 0.5


def test_levels_keep_the_coarsest_box_side():
    assert levels_for(30, 40) == 1
    assert levels_for(80, 40) == 2
    assert levels_for(1000, 40) == 5


def test_a_box_near_the_bottom_edge_is_still_found_after_a_large_shift():
    # the camera pitches: the image moves 14 px up between two frames; the box's search window
    # reaches past the bottom edge, which once skipped the search (and the fit then failed)
    key = _texture(7, shape=(240, 640))
    cur = _zoomed(key, 1.03, 0.0, -14.0)
    box = (270.0, 150.0, 100.0, 80.0)
    found = align(Pyramid(key, 5), Pyramid(cur, 5), box, (1.0, 0.0, 0.0), search=0.03)
    assert found is not None and found.ncc > 0.9
    # the zoom is about the image centre: the box's own motion is a scale and a shift
    cx, cy = 320.0, 120.0
    bx, by = box[0] + box[2] / 2, box[1] + box[3] / 2
    assert abs(found.scale / 1.03 - 1) < 0.005
    assert abs(found.ty - ((cy + 1.03 * (by - cy) - 14.0) - by)) < 0.5
    assert abs(found.tx - ((cx + 1.03 * (bx - cx)) - bx)) < 0.5


@pytest.mark.parametrize("seed", range(10))
def test_a_stale_guess_is_recovered_by_the_scale_search(seed: int):
    # frames lost: a fine-grained texture grew by 25 % since the key frame and the guess still
    # says 1; Gauss-Newton from 1 alone lands on the right scale for about half of these
    from ttcbench_segmenters.seeding import COAST_SCALES

    key = _texture(seed, grain=1.5)
    cur = _zoomed(key, 1.25, 0.0, 0.0)
    box = (110.0, 80.0, 100.0, 80.0)
    found = align(Pyramid(key, 5), Pyramid(cur, 5), box, (1.0, 0.0, 0.0), scales=COAST_SCALES)
    assert found is not None and abs(found.scale / 1.25 - 1) < 0.005 and found.ncc > 0.95


def _rolled(img: np.ndarray, s: float, roll_deg: float, tx: float, ty: float) -> np.ndarray:
    """``img`` after a zoom by ``s`` and a roll about the image centre, then a shift."""
    h, w = img.shape
    warp = cv2.getRotationMatrix2D((w / 2, h / 2), -roll_deg, s)  # OpenCV: counter-clockwise
    warp[:, 2] += (tx, ty)
    return cv2.warpAffine(img, warp, (w, h), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_REFLECT)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), s=st.floats(0.95, 1.15), roll=st.floats(-4, 4),
       tx=st.floats(-8, 8), ty=st.floats(-8, 8))
def test_a_roll_between_the_frames_is_recovered_with_the_scale(seed, s, roll, tx, ty):
    key = _texture(seed)
    cur = _rolled(key, s, roll, tx, ty)
    box = (110.0, 80.0, 100.0, 80.0)  # centred on the image: the roll is about its centre
    found = align(Pyramid(key, 5), Pyramid(cur, 5), box, (1.0, 0.0, 0.0), rotation=True)
    assert found is not None
    assert abs(found.scale / s - 1) < 0.005
    assert abs(np.degrees(found.roll) - roll) < 0.1
    assert abs(found.tx - tx) < 0.5 and abs(found.ty - ty) < 0.5
    assert found.ncc > 0.95


def test_without_the_roll_a_rolled_frame_correlates_worse():
    key = _texture(3, shape=(480, 640))
    cur = _rolled(key, 1.04, 3.0, 0.0, 0.0)
    box = (170.0, 90.0, 300.0, 300.0)
    pk, pc = Pyramid(key, 5), Pyramid(cur, 5)
    rolled = align(pk, pc, box, (1.0, 0.0, 0.0), rotation=True)
    plain = align(pk, pc, box, (1.0, 0.0, 0.0), rotation=False)
    assert rolled is not None and rolled.ncc > 0.95
    assert plain is None or plain.ncc < rolled.ncc - 0.1
