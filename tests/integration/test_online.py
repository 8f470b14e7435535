"""Online equals offline for the built-in pairs: Pipeline.step gives what ttcbench run stored."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import ttcbench
from ttcbench._cell import COLLISION_FRAME_PRED, SIZE_MEAS, TTC_HI, TTC_LO, TTC_PRED
from ttcbench._finished.load import load_run

SCENE = {"frames": 45, "fps": 30, "seed": 3,
         "noise": {"sensor_std": 2.0, "jpeg_quality": 80},
         "obstacle": {"shape": "cylinder", "color": "red", "distance_m": 3.0},
         "motion": {"speed_mps": 1.0}}


@pytest.mark.parametrize("pair", ["color/imm", "direct/arima", "contour/scalar-kalman"])
def test_the_same_pair_online_and_offline_agrees_to_the_last_digit(tmp_path: Path, pair: str):
    seg, model = pair.split("/")
    out = tmp_path / "out"
    run = ttcbench.run(_config(tmp_path, seg, model), out=out, plots=False)
    (cell,) = load_run(run.path).cells.values()
    from ttcbench._sources import SyntheticSource

    source = SyntheticSource(**SCENE)
    pipe = ttcbench.Pipeline.from_run(out, camera=source.camera, target=source.target)
    for k, frame in enumerate(source.frames()):
        f = pipe.step(frame)
        for mine, col in ((f.size_px, SIZE_MEAS), (f.ttc_frames, TTC_PRED),
                          (f.contact_frame, COLLISION_FRAME_PRED)):
            theirs = float(cell[col][k])
            assert mine == theirs or (math.isnan(mine) and math.isnan(theirs)), \
                (pair, k, col.name, mine, theirs)
        if f.interval_frames is not None:
            assert f.interval_frames == (cell[TTC_LO][k], cell[TTC_HI][k])


def _config(folder: Path, seg: str, model: str) -> Path:
    import yaml

    path = folder / "c.yaml"
    path.write_text(yaml.safe_dump({"name": "online", "segmenters": [seg], "models": [model],
                                    "sequences": [{"name": "a", "synthetic": SCENE,
                                                   "target": {"color": "red"}}]}))
    return path
