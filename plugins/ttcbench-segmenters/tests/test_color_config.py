"""Bad colour parameters in a config: exit 2 with one line naming the problem."""

from pathlib import Path

import pytest
import yaml

from ttcbench._cli import main

SCENE = {"frames": 10, "width": 160, "height": 120, "focal_px": 125,
         "obstacle": {"shape": "cylinder", "color": "red", "distance_m": 1.2}}


@pytest.mark.parametrize(("segmenter", "message"), [
    ({"color": {"color": {"ranges": [[[0, 0, 0], [180, 255, 255]]]}}},
     "H must be in 0..179 (got 180)"),
    ({"color": {"color": {"ranges": [[[0, 0, 0], [10, 300, 255]]]}}},
     "S must be in 0..255 (got 300)"),
    ({"color": {"color": "purple"}}, "unknown colour preset 'purple'"),
    ("colour", "unknown segmenter 'colour'; available: color"),
])
def test_bad_colour_exits_2_with_one_line(tmp_path: Path, capsys, segmenter, message):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"name": "t", "sequences": [{"name": "a", "synthetic": SCENE}],
                                   "segmenters": [segmenter], "models": ["scalar-kalman"]}))
    pytest.importorskip("ttcbench_kalman")
    out = tmp_path / "out"
    assert main(["run", str(cfg), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not out.exists()
