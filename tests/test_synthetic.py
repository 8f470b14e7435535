import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from ttcbench._sources.motion import Motion, Phase
from ttcbench._sources.render import Renderer
from ttcbench._sources.scene import SceneParams


def _rows_and_cols(img, color_mask):
    ys, xs = np.nonzero(color_mask(img))
    return ys.max() - ys.min() + 1, xs.max() - xs.min() + 1


def _red(img):
    b, g, r = (img[..., i].astype(int) for i in range(3))
    return (r > 2 * g) & (r > 2 * b)


@pytest.mark.parametrize("distance", [0.6, 1.5, 3.0])
def test_projected_cylinder_height_matches_f_h_over_z(distance):
    scene = SceneParams(frames=2, obstacle={"shape": "cylinder", "distance_m": distance})
    img = Renderer(scene).render(0)
    rows, _cols = _rows_and_cols(img, _red)
    analytic = scene.focal_px * scene.obstacle.height_m / distance
    assert abs(rows - analytic) <= 1.0
    assert scene.ground_truth().size_px[0] == pytest.approx(analytic)


@pytest.mark.parametrize("distance", [0.5, 2.0])
def test_projected_sphere_height_matches_tangent_planes(distance):
    scene = SceneParams(frames=2, obstacle={"shape": "sphere", "color": "red",
                                            "radius_m": 0.1, "distance_m": distance})
    rows, _ = _rows_and_cols(Renderer(scene).render(0), _red)
    assert abs(rows - scene.ground_truth().size_px[0]) <= 1.0
    # far away the sphere's height tends to f * 2r / D, D the distance to the centre
    far = scene.focal_px * 0.2 / (distance + 0.1)
    assert scene.ground_truth().size_px[0] == pytest.approx(far, rel=0.05)


def test_box_width_is_exact():
    scene = SceneParams(frames=2, obstacle={"shape": "box", "color": "red", "width_m": 0.4,
                                            "distance_m": 2.0})
    _, cols = _rows_and_cols(Renderer(scene).render(0), _red)
    assert abs(cols - scene.focal_px * 0.4 / 2.0) <= 1.0


def test_constant_speed_ground_truth():
    scene = SceneParams(frames=210, obstacle={"distance_m": 2.8}, motion={"speed_mps": 0.35})
    gt = scene.ground_truth()
    # 2.8 m at 0.35 m/s = 8 s = 240 frames at 30 fps
    assert gt.collision_frame[0] == pytest.approx(240.0)
    assert np.allclose(gt.ttc_frames, 240.0 - np.arange(210))
    assert np.allclose(gt.distance_m, 2.8 - 0.35 * np.arange(210) / 30)


def test_braking_to_a_stop_has_no_collision_and_no_ttc_after_stopping():
    scene = SceneParams(frames=150, obstacle={"distance_m": 2.0},
                        motion={"speed_mps": 0.5, "phases": [{"start_s": 1.0,
                                                              "accel_mps2": -0.25}]})
    gt = scene.ground_truth()
    assert np.all(np.isnan(gt.collision_frame))
    # stops at t = 1 + 2 = 3 s (frame 90) after 0.5 + 0.5 = 1.0 m
    assert gt.distance_m[100] == pytest.approx(1.0)
    assert np.all(np.isnan(gt.ttc_frames[91:]))
    assert np.all(np.isfinite(gt.ttc_frames[:89]))


def test_off_path_obstacle_never_collides():
    scene = SceneParams(frames=50, obstacle={"lateral_m": 0.6})
    gt = scene.ground_truth()
    assert np.all(np.isnan(gt.ttc_frames)) and np.all(np.isnan(gt.collision_frame))


def test_motion_accelerating_contact_time():
    m = Motion(0.2, [Phase(1.0, 0.5)])
    # 0.2 m in the first second, then 0.2 t + 0.25 t^2 = 1.0 - 0.2 -> t = 1.45 s
    t = m.time_to_travel(1.0)
    tau = t - 1.0
    assert 0.2 + 0.2 * tau + 0.25 * tau * tau == pytest.approx(1.0)
    assert m.time_to_travel(1e9) < math.inf
    assert Motion(-0.1).time_to_travel(1.0) == math.inf


def test_rendering_is_deterministic_per_frame():
    scene = SceneParams(frames=5, width=160, height=120, focal_px=120,
                        noise={"sensor_std": 5, "light_flicker": 0.1, "bob_m": 0.01})
    a, b = Renderer(scene), Renderer(scene)
    assert np.array_equal(a.render(3), b.render(3))
    assert not np.array_equal(a.render(3), a.render(2))


def test_speed_profile_integrates_exactly_and_finds_contact():
    from ttcbench._sources.motion import ProfileMotion

    prof = ProfileMotion(np.array([0.0, 2.0, 4.0]), np.array([0.5, 0.5, 0.1]))
    const = Motion(0.5)
    t = np.array([0.0, 1.0, 2.0])
    assert prof.position(t) == pytest.approx(const.position(t))
    # 2-4 s: speed falls linearly 0.5 -> 0.1, travelled 2 x (0.5 + 0.1) / 2 = 0.6 m
    assert prof.position(np.array([4.0]))[0] == pytest.approx(1.6)
    assert prof.position(np.array([6.0]))[0] == pytest.approx(1.8)  # last speed kept
    assert prof.time_to_travel(1.0) == pytest.approx(2.0)
    assert prof.time_to_travel(1.8) == pytest.approx(6.0, abs=1e-6)
    assert ProfileMotion(np.array([0.0, 1.0]), np.array([0.2, 0.0])).time_to_travel(1.0) \
        == float("inf")


def test_swinging_speed_and_profile_scenes(tmp_path):
    from ttcbench._sources import SyntheticSource
    from ttcbench.errors import DataError

    src = SyntheticSource(frames=90, motion={"speed_mps": 0.4, "swing": 0.3,
                                              "swing_period_s": 2.0})
    gt = src.ground_truth()
    speed = np.diff(-gt.distance_m) * 30  # m/s between frames
    assert speed.max() == pytest.approx(0.52, abs=0.01)
    assert speed.min() == pytest.approx(0.28, abs=0.01)
    (tmp_path / "odo.csv").write_text("time_s,speed_mps\n0,0.3\n1,0.6\n2,0.3\n")
    src = SyntheticSource(base_dir=tmp_path, frames=60, motion={"profile": "odo.csv"})
    d = src.ground_truth().distance_m
    assert d[0] - d[30] == pytest.approx(0.45, abs=1e-9)  # trapezoid 0.3 -> 0.6 over 1 s
    (tmp_path / "bad.csv").write_text("time_s,speed_mps\n0,fast\n")
    with pytest.raises(DataError, match=r"bad\.csv:2: time_s and speed_mps must be numbers"):
        SyntheticSource(base_dir=tmp_path, frames=10, motion={"profile": "bad.csv"})


def _scene(**noise):
    return SceneParams(frames=30, fps=5, width=160, height=120, focal_px=150,
                       camera_height_m=0.5, seed=3,
                       obstacle={"shape": "door", "color": "brown", "width_m": 0.9,
                                 "height_m": 2.0, "distance_m": 4.0},
                       motion={"speed_mps": 0.5}, noise=noise)


def test_jpeg_compression_is_lossy_and_deterministic():
    clean, jpeg = Renderer(_scene()).render(5), Renderer(_scene(jpeg_quality=30)).render(5)
    assert jpeg.shape == clean.shape and not np.array_equal(jpeg, clean)
    assert np.abs(jpeg.astype(int) - clean).mean() < 8  # compression, not a new image
    assert np.array_equal(jpeg, Renderer(_scene(jpeg_quality=30)).render(5))


def test_shake_blur_softens_the_edges():
    def edge_energy(img):
        g = img.astype(float).mean(axis=2)
        return np.abs(np.diff(g, axis=1)).sum() + np.abs(np.diff(g, axis=0)).sum()

    sharp = np.mean([edge_energy(Renderer(_scene()).render(k)) for k in range(5)])
    blurred = np.mean([edge_energy(Renderer(_scene(blur_px=4.0)).render(k)) for k in range(5)])
    assert blurred < 0.9 * sharp


def test_exposure_steps_are_piecewise_constant_gains():
    from ttcbench._sources.render import _exposure_gains

    gains = _exposure_gains(_scene(exposure_step=0.2, exposure_every_s=1.0).model_copy(
        update={"frames": 500}))
    steps = np.flatnonzero(np.abs(np.diff(np.log(gains))) > 0)
    assert gains[0] == 1.0 and 50 <= steps.size <= 150  # about one a second at 5 fps
    assert np.allclose(_exposure_gains(_scene()), 1.0)


def test_yaw_jitter_moves_the_obstacle_sideways():
    def centre_x(img):
        brown = (img[:, :, 2] > img[:, :, 0] + 40) & (img[:, :, 1] < 120)
        return np.nonzero(brown)[1].mean()

    still = [centre_x(Renderer(_scene()).render(k)) for k in range(8)]
    shaken = [centre_x(Renderer(_scene(yaw_deg=3.0)).render(k)) for k in range(8)]
    assert np.std(still) < 0.5 < np.std(shaken)


def test_a_roll_turns_the_image_about_the_principal_point_and_leaves_other_noise_alone():
    import cv2

    class Rolled(Renderer):
        def _roll(self, rng):
            super()._roll(rng)  # the draw, as a rolled scene makes it
            return math.radians(4.0)

    plain = Renderer(_scene()).render(5)
    rolled = Rolled(_scene(roll_deg=1.0)).render(5)
    h, w = plain.shape[:2]
    # positive roll: the image content turns clockwise (OpenCV's angles: counter-clockwise)
    turned = cv2.warpAffine(plain, cv2.getRotationMatrix2D(((w - 1) / 2, (h - 1) / 2), -4.0,
                                                          1.0), (w, h))
    inner = (slice(20, h - 20), slice(20, w - 20))
    diff = np.abs(rolled[inner].astype(int) - turned[inner]).mean()
    assert diff < 0.35 * np.abs(rolled[inner].astype(int) - plain[inner]).mean()
    # a scene without roll draws nothing for it: its frames are the ones rendered before
    # roll existed, frame for frame (the same noise after the draw)
    a = Renderer(_scene(sensor_std=3.0, yaw_deg=1.0)).render(4)
    b = Renderer(_scene(sensor_std=3.0, yaw_deg=1.0, roll_deg=0.0)).render(4)
    assert np.array_equal(a, b)


def test_a_door_stands_in_its_wall_and_is_the_nearest_surface():
    scene = _scene()
    gt = scene.ground_truth()
    assert gt.distance_m[0] == pytest.approx(4.0)
    assert gt.size_px[0] == pytest.approx(150 * 2.0 / 4.0, rel=0.05)  # the leaf's height
    img = Renderer(scene).render(0)
    row = img[60].astype(int)
    brown = np.flatnonzero((row[:, 2] > row[:, 0] + 40) & (row[:, 1] < 120))
    assert brown.size == pytest.approx(150 * 0.9 / 4.0, abs=3)  # the leaf's width


_EXTREME = dict(
    distance_m=st.floats(1e-6, 1e4), speed_mps=st.floats(-1e3, 1e3),
    size_m=st.floats(1e-6, 1e3), fps=st.floats(1e-3, 1e6), focal_px=st.floats(1.0, 1e6),
    camera_height_m=st.floats(1e-6, 1e3), accel=st.floats(-1e3, 1e3),
    lateral_m=st.floats(-1e4, 1e4), shape=st.sampled_from(["cylinder", "sphere", "box", "car",
                                                           "door", "wall"]))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**_EXTREME)
@example(distance_m=2.8, speed_mps=1e-310, size_m=0.3, fps=30.0, focal_px=500.0,  # subnormal
         camera_height_m=0.15, accel=0.0, lateral_m=0.0, shape="cylinder")
@example(distance_m=1.0, speed_mps=0.0, size_m=1e-6, fps=0.001, focal_px=1.0,  # a micron sphere
         camera_height_m=1.0, accel=90.0, lateral_m=0.0, shape="sphere")
@example(distance_m=1e4, speed_mps=0.0, size_m=1e-6, fps=0.0625, focal_px=1e6,
         camera_height_m=1e-6, accel=-1.0, lateral_m=0.0, shape="sphere")
def test_scenes_at_the_bounds_render_without_a_numpy_warning(distance_m, speed_mps, size_m, fps,
                                                              focal_px, camera_height_m, accel,
                                                              lateral_m, shape):
    """Every value the parameters accept renders quietly: an overflow in the float32 renderer
    printed numpy's RuntimeWarnings (and frames of noise) before the bounds."""
    import warnings

    scene = SceneParams(
        frames=3, fps=fps, focal_px=focal_px, width=48, height=32,
        camera_height_m=camera_height_m,
        obstacle={"shape": shape, "distance_m": distance_m, "lateral_m": lateral_m,
                  "radius_m": size_m, "height_m": size_m, "width_m": size_m,
                  "texture": "print"},
        motion={"speed_mps": speed_mps, "phases": [{"start_s": 0.0, "accel_mps2": accel}]},
        noise={"sensor_std": 255.0, "bob_m": size_m, "blur_px": 50.0})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        renderer = Renderer(scene)
        frames = [renderer.render(k) for k in range(scene.frames)]
        gt = scene.ground_truth()
    assert all(f.dtype == np.uint8 and f.shape == (32, 48, 3) for f in frames)
    assert not np.isinf(gt.ttc_frames).any()


@pytest.mark.parametrize("change, message", [
    ({"fps": 1e300}, r"'fps' must be <= 1e\+06"),
    ({"focal_px": 1e7}, r"'focal_px' must be <= 1e\+06"),
    ({"obstacle": {"distance_m": 1e300}}, "'obstacle.distance_m' must be <= 10000"),
    ({"obstacle": {"radius_m": 1e-300}}, r"'obstacle.radius_m' must be >= 1e-06"),
    ({"motion": {"speed_mps": -1e5}}, "'motion.speed_mps' must be >= -1000")])
def test_scenes_beyond_what_a_camera_sees_are_refused_naming_the_key(change, message):
    from ttcbench._api.params import validate_params
    from ttcbench.errors import ConfigError

    with pytest.raises(ConfigError, match=message):
        validate_params(SceneParams, change, where="synthetic")


def test_a_camera_beyond_real_rates_or_focal_lengths_is_refused():
    from ttcbench import Camera

    for kw, message in (({"fps": 1e-300}, "'fps' must be in"),
                        ({"focal_px": 1e9}, "'focal_px' must be in")):
        with pytest.raises(ValueError, match=message):
            Camera(**{"focal_px": 500.0, "fps": 30.0, **kw})


def _corridor(**corridor):
    return SceneParams(frames=10, fps=5, width=320, height=240, focal_px=200,
                       camera_height_m=1.2, seed=2, obstacle={"shape": "wall", "distance_m": 5.0},
                       motion={"speed_mps": 1.0}, corridor=corridor)


def test_a_corridor_shows_its_end_wall_between_the_side_walls_and_keeps_the_truth():
    from ttcbench._sources.synthetic import SyntheticSource

    scene, open_ = _corridor(width_m=2.0, lateral_m=0.4), _corridor().model_copy(
        update={"corridor": None})
    walled, plain = Renderer(scene).render(0), Renderer(open_).render(0)
    # on the row of the horizon only the side walls differ from the open scene: the end
    # wall's span is f W / D wide, its centre f x lateral / D right of the image centre
    row = np.abs(walled[119].astype(int) - plain[119]).max(axis=1) == 0
    cols = np.flatnonzero(row)
    assert cols.size == pytest.approx(200 * 2.0 / 5.0, abs=2)
    assert cols.mean() == pytest.approx(159.5 + 200 * 0.4 / 5.0, abs=1.5)
    # above the end wall, the ceiling (2.6 m up: 1.4 m above the camera) is brighter grey
    top = 119.5 - 200 * 1.4 / 5.0
    assert not np.array_equal(walled[: int(top) - 3], plain[: int(top) - 3])
    gt, gt_open = scene.ground_truth(), open_.ground_truth()
    assert np.array_equal(gt.ttc_frames, gt_open.ttc_frames)
    assert np.array_equal(gt.distance_m, gt_open.distance_m)
    # the target is the end wall, as a user would mark it (a wall in the open has none)
    x, y, w, h = SyntheticSource(**scene.model_dump()).target.roi
    assert w == pytest.approx(80, abs=6) and h == pytest.approx(200 * 2.6 / 5.0, abs=6)
    assert x + w / 2 == pytest.approx(159.5 + 16, abs=3)
    assert y == pytest.approx(top, abs=4)  # the ceiling's edge at the end wall
    assert SyntheticSource(**open_.model_dump()).target.roi is None


def test_a_corridor_too_narrow_for_the_robot_is_refused():
    with pytest.raises(ValueError, match="must fit"):
        _corridor(width_m=0.5, lateral_m=0.1)
    with pytest.raises(ValueError, match="must fit"):
        _corridor(height_m=1.0)
