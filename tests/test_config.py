from pathlib import Path

import pytest

from ttcbench._run.resolve import load_config, parse_config
from ttcbench.errors import ConfigError

from .conftest import short_scene, write_config


def _base(**over):
    data = {"name": "t", "sequences": [{"name": "a", "synthetic": short_scene()}],
            "segmenters": [{"saturated": {}}], "models": ["inverse-line"]}
    data.update(over)
    return data


def test_valid_config_resolves(host):
    cfg = parse_config(_base(), host)
    assert [s.name for s in cfg.sequences] == ["a"]
    assert cfg.sequences[0].target.color == "red"
    assert cfg.models[0].label == "inverse-line"
    assert cfg.models[0].params["window"] == 10


def test_repeated_plugin_gets_distinct_labels(host):
    cfg = parse_config(_base(models=["inverse-line", {"inverse-line": {"window": 20}}]), host)
    assert [m.label for m in cfg.models] == ["inverse-line", "inverse-line(window=20)"]


@pytest.mark.parametrize(("data", "message"), [
    (_base(sequnces=[]), "unknown key 'sequnces' (did you mean 'sequences'?)"),
    # the typo, not the key it leaves missing
    ({k if k != "segmenters" else "segmentrs": v for k, v in _base().items()},
     "unknown key 'segmentrs' (did you mean 'segmenters'?)"),
    (_base(sequences=[]), "'sequences' must be a non-empty list"),
    (_base(segmenters=[]), "'segmenters' must be a non-empty list"),
    (_base(models=["inverse-lin"]),
     "models[0]: unknown model 'inverse-lin'; available: inverse-line"),
    (_base(models=[{"inverse-line": {"window": 1}}]),
     "models[0].inverse-line: 'window' must be >= 2 (got 1)"),
    (_base(models=[{"inverse-line": {"windw": 2}}]),
     "unknown key 'windw' (did you mean 'window'?)"),
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(), "fps": -3}}]),
     "sequences[0].synthetic: 'fps' must be > 0 (got -3)"),
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(), "focal_px": 0}}]),
     "'focal_px' must be > 0 (got 0)"),
    (_base(sequences=[{"name": "a", "synthtic": {}}]),
     "unknown source 'synthtic'; available: synthetic"),
    (_base(sequences=[{"name": "a", "folder": {"path": "does/not/exist", "fps": 30,
                                               "focal_px": 500}}]), "is not a directory"),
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


def test_duplicate_keys_alias_bombs_and_binary_files_are_refused(host, tmp_path: Path):
    dup = tmp_path / "dup.yaml"
    dup.write_text("name: a\nmodels: [x]\nmodels: [y]\n")
    with pytest.raises(ConfigError, match=r"dup\.yaml:3:1: duplicate key 'models'"):
        load_config(dup, host)
    bomb = tmp_path / "bomb.yaml"
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 9):
        refs = ", ".join([f"*a{i - 1}"] * 9)
        lines.append(f"a{i}: &a{i} [{refs}]")
    lines.append("description: *a8")
    bomb.write_text("\n".join(lines) + "\n")
    with pytest.raises(ConfigError, match="expands to more than"):
        load_config(bomb, host)
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(ConfigError, match="is not UTF-8 text"):
        load_config(binary, host)
    anchors = tmp_path / "anchors.yaml"  # merge keys and ordinary aliases still work
    anchors.write_text("x-s: &s {frames: 10, width: 64, height: 48, focal_px: 50}\n"
                       "name: t\nsequences: [{name: a, synthetic: {<<: *s, seed: 1}}]\n"
                       "segmenters: [saturated]\nmodels: [inverse-line]\n")
    assert load_config(anchors, host).sequences[0].source.params.seed == 1


@pytest.mark.parametrize(("data", "message"), [
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(), "fps": float("inf")}}]),
     "'fps': input should be a finite number"),
    (_base(sequences=[{"name": "a", "synthetic": {**short_scene(),
                                                  "motion": {"speed_mps": float("nan")}}}]),
     "finite number"),
    (_base(models=[{"inverse-line": {"window": float("inf")}}]), "'window'"),
    (_base(sequences=[{"name": "x" * 300, "synthetic": short_scene()}]),
     "must be 1-80 letters"),
    (_base(sequences=[{"name": "a\n", "synthetic": short_scene()}]), "must be 1-80 letters"),
    (_base(sequences=[{"name": "a", "seeds": [True], "synthetic": short_scene()}]),
     "expected a non-empty list of integers"),
])
def test_non_finite_numbers_and_bad_names_are_refused(host, data, message):
    with pytest.raises(ConfigError) as err:
        parse_config(data, host)
    assert message in str(err.value)


def test_long_plugin_labels_give_short_plot_names():
    from ttcbench._report.plots import _safe

    label = "color(color={'ranges': " + "[[0, 90, 50], [10, 255, 255]], " * 17 + "})"
    assert len(_safe(label)) == 60 and _safe(label) != _safe(label + "x")
    assert _safe("red-cylinder") == "red-cylinder"


def test_the_shared_data_folder_is_found_beside_the_project_of_the_config(tmp_path,
                                                                          monkeypatch):
    from ttcbench._paths import data_dir

    monkeypatch.delenv("TTCBENCH_DATA", raising=False)
    (tmp_path / "shared" / "data").mkdir(parents=True)
    (tmp_path / "project" / "configs").mkdir(parents=True)
    (tmp_path / "a" / "b").mkdir(parents=True)
    monkeypatch.chdir(tmp_path / "a" / "b")  # no ../shared/data from here
    assert data_dir(tmp_path / "project" / "configs") == tmp_path / "shared" / "data"
    monkeypatch.setenv("TTCBENCH_DATA", str(tmp_path / "a"))
    assert data_dir(tmp_path / "project" / "configs") == tmp_path / "a"
