from pathlib import Path

import pytest

from ttcbench._run.resolve import load_config, parse_config
from ttcbench.errors import ConfigError

from .conftest import short_scene, write_config


def _base(**over):
    data = {"name": "t", "sequences": [{"name": "a", "synthetic": short_scene()}],
            "segmenters": [{"color": {}}], "models": ["scalar-kalman"]}
    data.update(over)
    return data


def test_valid_config_resolves(host):
    cfg = parse_config(_base(), host)
    assert [s.name for s in cfg.sequences] == ["a"]
    assert cfg.sequences[0].target.color == "red"
    assert cfg.models[0].label == "scalar-kalman"
    assert cfg.models[0].params["sigma_px"] == 1.0


def test_repeated_plugin_gets_distinct_labels(host):
    cfg = parse_config(_base(models=["scalar-kalman", {"scalar-kalman": {"rate_window": 20}}]),
                       host)
    assert [m.label for m in cfg.models] == ["scalar-kalman", "scalar-kalman(rate_window=20)"]


@pytest.mark.parametrize(("data", "message"), [
    (_base(sequnces=[]), "unknown key 'sequnces' (did you mean 'sequences'?)"),
    (_base(sequences=[]), "'sequences' must be a non-empty list"),
    (_base(segmenters=[]), "'segmenters' must be a non-empty list"),
    (_base(models=["scalar-kalmn"]),
     "models[0]: unknown model 'scalar-kalmn'; available: scalar-kalman"),
    (_base(models=[{"scalar-kalman": {"sigma_px": -2}}]),
     "models[0].scalar-kalman: 'sigma_px' must be > 0 (got -2)"),
    (_base(models=[{"scalar-kalman": {"sigma": 2}}]),
     "unknown key 'sigma' (did you mean 'sigma_px'?)"),
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(), "fps": -3}}]),
     "sequences[0].synthetic: 'fps' must be > 0 (got -3)"),
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(), "focal_px": 0}}]),
     "'focal_px' must be > 0 (got 0)"),
    (_base(sequences=[{"name": "a", "synthtic": {}}]),
     "unknown source 'synthtic'; available: synthetic"),
    (_base(sequences=[{"name": "a", "folder": {"path": "does/not/exist", "fps": 30,
                                               "focal_px": 500}}]), "is not a directory"),
    (_base(segmenters=[{"color": {"color": {"ranges": [[[0, 0, 0], [190, 255, 255]]]}}}]),
     "H must be in 0..179 (got 190)"),
    (_base(sequences=[{"name": "a", "synthetic": short_scene()},
                      {"name": "a", "synthetic": short_scene()}]), "repeated: a"),
    (_base(metrics={"horizon_frames": 0}), "'horizon_frames' must be >= 1 (got 0)"),
    ([1, 2], "a config must be a mapping"),
])
def test_config_errors_name_the_problem(host, data, message):
    with pytest.raises(ConfigError) as err:
        parse_config(data, host)
    assert message in str(err.value)


def test_yaml_syntax_error_has_line_and_column(host, tmp_path: Path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: x\nsequences: [\n  - a: b\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml:\d+:\d+: YAML syntax error"):
        load_config(path, host)


def test_paths_are_relative_to_the_config(host, tmp_path: Path):
    (tmp_path / "imgs").mkdir()
    import cv2
    import numpy as np
    cv2.imwrite(str(tmp_path / "imgs" / "a.png"), np.zeros((8, 8, 3), np.uint8))
    path = write_config(tmp_path / "c.yaml", _base(
        camera={"focal_px": 400, "fps": 10},
        sequences=[{"name": "f", "folder": {"path": "imgs"}, "target": {"color": "red"}}]))
    cfg = load_config(path, host)
    assert cfg.sequences[0].source.camera.focal_px == 400
    assert cfg.sequences[0].source.camera.fps == 10
