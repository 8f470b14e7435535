"""``ttcbench tune``: the same protocol for every plugin, on the dev split, resumable."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import yaml

from ttcbench import tunable
from ttcbench._api.tuning import search_space

from .conftest import default_sigint, run_cli, short_scene, write_config


def _suite(tmp_path: Path, **extra) -> Path:
    """Two scenarios, each with a dev seed and a test seed; the reference plugins."""
    scenes = [short_scene(frames=30), short_scene(frames=30, obstacle={
        "shape": "cylinder", "color": "red", "distance_m": 1.5})]
    return write_config(tmp_path / "c.yaml", {
        "name": "tiny", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "metrics": {"rank_by": "rte_median"},
        "sequences": [{"name": f"sc{i}", "seeds": [1, 2], "split": {"dev": [1]},
                       "synthetic": scene} for i, scene in enumerate(scenes)], **extra})


def _trials(out: Path, study: str) -> int:
    import optuna

    s = optuna.load_study(study_name=study, storage=f"sqlite:///{out / 'study.db'}")
    return len([t for t in s.trials if t.state.is_finished()])


def test_every_plugin_with_a_space_gets_the_same_budget_and_the_table_says_so(tmp_path):
    out = tmp_path / "tune"
    res = run_cli("tune", str(_suite(tmp_path)), "--trials", "3", "--out", str(out),
                  "--workers", "1")
    assert res.returncode == 0, res.stderr
    # the reference plugins are outside distributions: their spaces, with no core change
    assert _trials(out, "segmenter/saturated") == 3
    assert _trials(out, "model/saturated/inverse-line") == 3
    with (out / "tune.csv").open() as fh:
        rows = {r["model"]: r for r in csv.DictReader(fh)}
    assert set(rows) == {"inverse-line", "twopoint"}
    line = rows["inverse-line"]
    assert line["segmenter_trials"] == "3" and line["model_trials"] == "3"
    assert rows["twopoint"]["model_trials"] == "0"  # declares no space: tuned over nothing
    import optuna

    study = optuna.load_study(study_name="model/saturated/inverse-line",
                              storage=f"sqlite:///{out / 'study.db'}")
    assert study.trials[0].params == {"window": 10}  # the default is trial 0
    assert study.best_value <= study.trials[0].value
    assert line["default_test"] and line["tuned_test"]  # checked on test
    md = (out / "tune.md").read_text()
    assert "model 'twopoint' declares no search space" in md
    assert "| saturated | inverse-line |" in md
    tuned = yaml.safe_load((out / "tuned.yaml").read_text())
    assert tuned["format"] == 1 and tuned["suite"] == "tiny"
    assert set(tuned["models"]) <= {"saturated/inverse-line"}


def test_tuned_yaml_runs_with_params_and_a_tune_resumes(tmp_path):
    cfg, out = _suite(tmp_path), tmp_path / "tune"
    assert run_cli("tune", str(cfg), "--trials", "2", "--out", str(out),
                   "--workers", "0").returncode == 0
    res = run_cli("tune", str(cfg), "--trials", "4", "--out", str(out), "--workers", "0")
    assert res.returncode == 0, res.stderr
    assert _trials(out, "model/saturated/inverse-line") == 4  # 2 more, not 4 more
    tuned = yaml.safe_load((out / "tuned.yaml").read_text())
    tuned["models"] = {"saturated/inverse-line": {"window": 7}}
    tuned["segmenters"] = {"saturated": {"s_min": 90}}
    (tmp_path / "t.yaml").write_text(yaml.safe_dump(tuned))
    run = tmp_path / "run"
    res = run_cli("run", str(cfg), "--params", str(tmp_path / "t.yaml"), "--out", str(run),
                  "--no-plots")
    assert res.returncode == 0, res.stderr
    record = json.loads((run / "run.json").read_text())
    assert record["pair_params"]["saturated/inverse-line"]["window"] == 7
    assert record["segmenters"][0]["params"]["s_min"] == 90


@pytest.mark.parametrize(("params", "line"), [
    ({"models": {"saturated/nope": {}}}, "pair 'saturated/nope' is not in the config"),
    ({"segmenters": {"colour": {}}}, "segmenter 'colour' is not in the config"),
    ({"models": {"saturated/inverse-line": {"window": 1}}}, "window"),
])
def test_a_params_file_that_does_not_fit_the_config_is_one_line(tmp_path, params, line):
    doc = {"format": 1, "suite": "tiny", "metric": "rte_median", **params}
    (tmp_path / "t.yaml").write_text(yaml.safe_dump(doc))
    res = run_cli("run", str(_suite(tmp_path)), "--params", str(tmp_path / "t.yaml"),
                  "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and line in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and not (tmp_path / "o").exists()


def test_a_suite_without_dev_data_or_a_folder_of_another_tune_is_refused(tmp_path):
    cfg = write_config(tmp_path / "t.yaml", {
        "name": "nodev", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": "a", "synthetic": short_scene(frames=20)}]})
    res = run_cli("tune", str(cfg), "--trials", "2", "--out", str(tmp_path / "x"))
    assert res.returncode == 2 and "has no dev sequences" in res.stderr
    out = tmp_path / "tune"
    assert run_cli("tune", str(_suite(tmp_path)), "--trials", "1", "--out", str(out),
                   "--workers", "0").returncode == 0
    res = run_cli("tune", str(_suite(tmp_path)), "--trials", "1", "--out", str(out),
                  "--seed", "5", "--workers", "0")
    assert res.returncode == 2 and "holds a tune of another config or seed" in res.stderr


def test_tunable_declares_a_space_and_refuses_an_empty_one():
    from pydantic import BaseModel, Field

    class P(BaseModel):
        a: float = Field(1.0, json_schema_extra=tunable(0.1, 10, log=True))
        b: int = Field(3, json_schema_extra=tunable(1, 9))
        c: str = Field("x", json_schema_extra=tunable(choices=["x", "y"]))
        d: float = 2.0

    dims = {d.name: d for d in search_space(P)}
    assert set(dims) == {"a", "b", "c"}
    assert dims["a"].log and dims["b"].kind == "int" and dims["c"].choices == ("x", "y")
    for bad in ({"low": 1, "high": 1}, {"low": 0, "high": 1, "log": True}, {"choices": []}):
        with pytest.raises(ValueError):
            tunable(**bad)


def test_a_tune_stopped_by_ctrl_c_says_how_to_resume_and_resumes(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    cfg, out = _suite(tmp_path), tmp_path / "tune"
    cmd = [sys.executable, "-m", "ttcbench", "tune", str(cfg), "--trials", "40", "--out",
           str(out), "--workers", "0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_sigint)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and _finished(out, "segmenter/saturated") < 2:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted; the studies are kept in" in err and "Traceback" not in err
    done = _finished(out, "segmenter/saturated")
    assert 2 <= done < 40
    res = run_cli("tune", str(cfg), "--trials", "40", "--out", str(out), "--workers", "0")
    assert res.returncode == 0, res.stderr
    assert _trials(out, "segmenter/saturated") == 40  # the finished ones were kept


def _finished(out: Path, study: str) -> int:
    if not (out / "study.db").is_file():
        return 0
    try:
        return _trials(out, study)
    except Exception:  # the study is not written yet
        return 0
