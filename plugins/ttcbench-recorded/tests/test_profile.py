"""python -m ttcbench_recorded.profile: a drive's closing speed for a rendered replay."""

from __future__ import annotations

import numpy as np
import pytest
from recorded_fixtures import SPEED, Z0, make_drive

from ttcbench_recorded.profile import main, speed_profile


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    return make_drive(tmp_path_factory.mktemp("kitti"))


def test_the_profile_is_the_lidar_closing_speed(drive):
    t, v, d0 = speed_profile(drive.path)
    assert d0 == pytest.approx(Z0, abs=0.1)
    assert np.all(np.diff(t) > 0) and t[0] == 0.0
    assert np.median(v) == pytest.approx(SPEED, rel=0.05)


def test_the_command_writes_the_csv_and_refuses_a_missing_drive(drive, tmp_path, capsys):
    out = tmp_path / "cache" / "profiles" / "drive.csv"
    assert main([str(drive.path), str(out)]) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "time_s,speed_mps" and len(lines) > 10
    assert "first distance" in capsys.readouterr().out
    assert main([str(tmp_path / "nowhere"), str(tmp_path / "x.csv")]) == 2
    assert "not a directory" in capsys.readouterr().err
