"""keypoints, expansion, direct: the relative size follows 1/distance on textured scenes."""

import functools

import numpy as np
import pytest

from ttcbench._sources import SyntheticSource
from ttcbench_segmenters import DirectSegmenter, ExpansionSegmenter, KeypointsSegmenter

NOISE = {"sensor_std": 3.0, "light_flicker": 0.02, "bob_m": 0.002, "pitch_deg": 0.2}
SCENES = {
    "printed-box": {"obstacle": {"shape": "box", "color": "yellow", "texture": "print",
                                 "distance_m": 2.5}},
    "car": {"obstacle": {"shape": "car", "width_m": 0.6, "height_m": 0.45, "depth_m": 0.5,
                         "distance_m": 3.0, "texture": "print"}},
    "wall": {"obstacle": {"shape": "wall", "distance_m": 2.5, "texture": "print"}},
}


@functools.cache
def _rendered(name: str, frames: int) -> tuple[SyntheticSource, tuple[np.ndarray, ...]]:
    """A scene's frames, rendered once for every segmenter measured on it."""
    src = SyntheticSource(frames=frames, motion={"speed_mps": 0.4}, noise=NOISE, **SCENES[name])
    return src, tuple(f for f in src.frames() if f is not None)


def _sizes(cls, name, frames=120, **params):
    src, images = _rendered(name, frames)
    seg = cls(src.target, **params)
    sizes = np.array([np.nan if (d := seg.segment(f)) is None else d.size for f in images])
    return sizes, src.ground_truth().distance_m


@pytest.mark.parametrize(("cls", "scene", "tol"), [
    (KeypointsSegmenter, "printed-box", 0.03), (KeypointsSegmenter, "car", 0.03),
    (ExpansionSegmenter, "printed-box", 0.05), (ExpansionSegmenter, "car", 0.03),
    (ExpansionSegmenter, "wall", 0.06),
    (DirectSegmenter, "printed-box", 0.03), (DirectSegmenter, "car", 0.03),
    (DirectSegmenter, "wall", 0.03),
])
def test_relative_size_times_distance_stays_constant(cls, scene, tol):
    sizes, dist = _sizes(cls, scene)
    assert np.isfinite(sizes).mean() >= 0.95
    ratio = sizes * dist / np.nanmedian((sizes * dist)[:5])
    assert np.nanmax(np.abs(ratio - 1)) <= tol, np.round(ratio[::10], 3)


def test_median_ratio_method_and_missing_texture():
    sizes, dist = _sizes(KeypointsSegmenter, "printed-box", frames=60,
                         scale_method="median_ratio")
    ratio = sizes * dist / np.nanmedian((sizes * dist)[:5])
    assert np.nanmax(np.abs(ratio - 1)) <= 0.05
    flat = np.full((120, 160, 3), 128, np.uint8)  # nothing to match: no measurement
    seg = KeypointsSegmenter()
    assert seg.segment(flat) is not None  # the first frame sets the initial box
    assert seg.segment(flat) is None


# a drone's camera in a corridor: 5 fps, shake, blur, exposure steps, JPEG, a painted wall
# whose only texture is a faint mottle (no corner for keypoints, gradients below expansion's)
CORRIDOR = {"fps": 5, "focal_px": 537, "width": 856, "height": 480, "camera_height_m": 1.2,
            "obstacle": {"shape": "wall", "distance_m": 6.0},
            "motion": {"speed_mps": 0.9, "phases": [{"start_s": 2.0, "accel_mps2": -0.1}]},
            "noise": {"sensor_std": 4.0, "light_flicker": 0.02, "pitch_deg": 1.0,
                      "yaw_deg": 1.0, "bob_m": 0.02, "blur_px": 2.5, "exposure_step": 0.15,
                      "jpeg_quality": 60}}


def test_direct_follows_a_painted_wall_through_shake_and_exposure_steps():
    src = SyntheticSource(frames=26, **CORRIDOR)  # 6 m to 2.3 m
    seg = DirectSegmenter(src.target)
    sizes = np.array([np.nan if (d := seg.segment(f)) is None else d.size for f in src.frames()])
    dist = src.ground_truth().distance_m
    assert np.isfinite(sizes).mean() >= 0.9
    ratio = sizes * dist / (sizes[0] * dist[0])
    assert np.nanmax(np.abs(ratio - 1)) <= 0.03, np.round(ratio, 3)


def test_direct_refuses_a_blank_image():
    flat = np.full((120, 160, 3), 128, np.uint8)
    seg = DirectSegmenter()
    assert seg.segment(flat) is not None  # the first frame sets the initial box
    assert seg.segment(flat) is None


@pytest.mark.parametrize("option, tried", [("never", [False]), ("when-needed", [False, True]),
                                           ("always", [True])])
def test_the_rotation_option_decides_which_fits_are_tried(monkeypatch, option, tried):
    from ttcbench_segmenters import direct
    from ttcbench_segmenters.photometric import Alignment

    calls = []

    def fake(*args, rotation, **kwargs):  # the scale-and-shift fit fails, the rolled one holds
        calls.append(rotation)
        return Alignment(1.05, 0.0, 0.0, 0.9, 1e-4, 0.03) if rotation else None

    monkeypatch.setattr(direct, "align", fake)
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 255, (120, 160, 3), dtype=np.uint8)
    seg = DirectSegmenter(rotation=option)
    assert seg.segment(frame) is not None  # the first frame sets the box
    found = seg.segment(frame)
    assert calls == tried
    assert (found is not None) == tried[-1]  # measured only where the rolled fit was tried


# (expansion is not among them: its flow from a textured key frame to a blank one is zero,
# and it reports that as a measured scale of 1 instead of a gap)
@pytest.mark.parametrize("cls", [DirectSegmenter, KeypointsSegmenter])
def test_a_chain_restarted_after_a_gap_keeps_the_growth_it_could_not_see(cls):
    # six blank frames (the camera blinded) end the chain (max_coast 5); the obstacle kept
    # growing meanwhile: the new chain starts from the size carried over the gap, so size x
    # distance stays what it was (from the stale size it dropped by the gap's growth, 12 %)
    src = SyntheticSource(frames=50, motion={"speed_mps": 1.2}, noise=NOISE, **SCENES["car"])
    frames = [f for f in src.frames() if f is not None]
    blank = np.full_like(frames[0], 128)
    seg = cls(src.target)
    sizes = np.array([np.nan if (d := seg.segment(blank if 20 <= k < 26 else f)) is None
                      else d.size for k, f in enumerate(frames)])
    dist = src.ground_truth().distance_m
    assert np.isnan(sizes[20:27]).all()  # the gap, and the restart frame: no measurement
    ratio = sizes * dist / np.nanmedian((sizes * dist)[:20])
    after = ratio[27:]
    assert np.isfinite(after).mean() >= 0.9
    # within 4 %: at a constant speed log S' = -log d grows ever faster, which a constant rate
    # carries over the gap a little short
    assert np.nanmax(np.abs(after - 1)) <= 0.04, np.round(after, 3)

