"""The lead obstacle of a scan: the cluster at the nearest lane surface, and its image box."""

from __future__ import annotations

import numpy as np
import pytest

from ttcbench_recorded.kitti import _outliers
from ttcbench_recorded.lidar import ClusterOptions, image_box, lead_obstacle

OPT = ClusterOptions(forward=(2.0, 20.0), lateral=2.0, height=(-1.5, -0.9), percentile=5.0,
                     min_points=20)


def _surface(x0, x1, y0, y1, z0, z1, step=0.05):
    """Points on the faces of a box (velodyne frame), a lidar's view of a vehicle."""
    xs, ys, zs = (np.arange(a, b + 1e-9, step) for a, b in ((x0, x1), (y0, y1), (z0, z1)))
    rear = np.array([(x0, y, z) for y in ys for z in zs])
    side = np.array([(x, y1, z) for x in xs for z in zs])
    return np.vstack([rear, side])


def _scan(truck_gap=1.5):
    car = _surface(8.0, 12.0, -0.85, 0.85, -1.45, -0.3)  # 1.7 m wide, 8 m ahead
    truck = _surface(7.0, 15.0, -0.85 - truck_gap - 2.5, -0.85 - truck_gap, -1.45, 0.5)
    road = np.array([(x, y, -1.73) for x in np.arange(2, 20, 0.3) for y in np.arange(-3, 3, 0.3)])
    pts = np.vstack([car, truck, road])
    return np.column_stack([pts, np.zeros(len(pts))]).astype(np.float32)


def _identity_camera(xyz):
    """Velodyne (x fwd, y left, z up) -> camera (x right, y down, z fwd), same origin."""
    return np.column_stack([-xyz[:, 1], -xyz[:, 2], xyz[:, 0]])


def _project(cam, f=700.0, cx=600.0, cy=180.0):
    return np.column_stack([f * cam[:, 0] / cam[:, 2] + cx, f * cam[:, 1] / cam[:, 2] + cy])


def test_the_cluster_is_the_lead_car_not_the_truck_beside_it():
    lead = lead_obstacle(_scan(), _identity_camera, OPT)
    assert lead is not None and lead.distance_m == pytest.approx(8.0, abs=0.01)
    lateral = -lead.points[:, 0]  # back to velodyne y
    assert lateral.min() == pytest.approx(-0.85, abs=0.01)
    assert lateral.max() == pytest.approx(0.85, abs=0.01)
    box = image_box(lead.points, _project, 1242, 375)
    assert box is not None
    assert box[2] == pytest.approx(700 * 1.7 / 8.0, rel=0.02)  # the rear face's width


def test_a_truck_within_the_link_distance_joins_the_cluster():
    # the definition, stated: obstacles closer than link_m are one obstacle
    lead = lead_obstacle(_scan(truck_gap=0.2), _identity_camera, OPT)
    assert lead is not None and (-lead.points[:, 0]).min() < -2.0


def test_too_few_lane_points_give_no_obstacle():
    road = np.array([(x, 0.0, -1.73, 0.0) for x in np.arange(2, 20, 0.5)], np.float32)
    assert lead_obstacle(road, _identity_camera, OPT) is None


def test_a_corrupt_distance_is_an_outlier_a_cut_in_is_not():
    d = 10.0 - 0.1 * np.arange(30)
    spike = d.copy()
    spike[12] = 1.75  # a corrupt scan: far off the line through its neighbours
    assert _outliers(spike, 1.0) == [12]
    cut_in = d.copy()
    cut_in[15:] -= 4.0  # a car cuts in: the neighbours change too
    assert _outliers(cut_in, 1.0) == []
    assert _outliers(d, 1.0) == []


def test_no_point_above_the_road_within_the_top_is_a_distance_without_a_box():
    from dataclasses import replace

    plate = np.array([(8.0, y, -1.0, 0.0) for y in np.arange(-0.8, 0.8, 0.02)], np.float32)
    lead = lead_obstacle(plate, _identity_camera, replace(OPT, top=-1.3))
    assert lead is not None and lead.distance_m == pytest.approx(8.0)
    assert len(lead.points) == 0 and image_box(lead.points, _project, 1242, 375) is None
