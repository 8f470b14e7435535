"""Bad input gets one clear error and exit 2; failing plugins fail only their cells."""

import contextlib
import csv
import json
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ttcbench._cli import main
from ttcbench._run.pipeline import segment_sequence
from ttcbench._run.resolve import load_config, parse_config
from ttcbench._sources import SyntheticSource
from ttcbench.errors import ConfigError
from ttcbench_reference import Saturated

from .conftest import run_cli, short_scene, write_config


def _good(**over):
    data = {"name": "t", "sequences": [{"name": "a", "synthetic": short_scene(frames=30)}],
            "segmenters": ["saturated"], "models": ["inverse-line"]}
    data.update(over)
    return data


def _seq(**source):
    return [{"name": "a", "synthetic": {**short_scene(frames=30), **source}}]


BAD_CONFIGS = [
    ("name: x\nsequences: [\n  - a: 1\n", "c.yaml:3:3: YAML syntax error"),
    ("name: x\nsequences: {a: 1\n", "YAML syntax error"),
    ("- just\n- a list\n", "a config must be a mapping"),
    ("", "a config must be a mapping"),
    (_good(sequnces=[]), "unknown key 'sequnces' (did you mean 'sequences'?)"),
    (_good(modles=[]), "did you mean 'models'?"),
    (_good(sequences=[]), "'sequences' must be a non-empty list"),
    (_good(segmenters=[]), "'segmenters' must be a non-empty list"),
    (_good(models=[]), "'models' must be a non-empty list"),
    (_good(sequences=_seq(fps=0)), "sequences[0].synthetic: 'fps' must be > 0 (got 0)"),
    (_good(sequences=_seq(fps=-3)), "'fps' must be > 0 (got -3)"),
    (_good(sequences=_seq(focal_px=-1)), "'focal_px' must be > 0 (got -1)"),
    (_good(sequences=_seq(frames="many")), "'frames'"),
    (_good(sequences=_seq(obstacle={"shape": "cone"})), "'obstacle.shape'"),
    (_good(sequences=_seq(noise={"sensr_std": 1})), "did you mean 'sensor_std'?"),
    (_good(sequences=[{"name": "a", "folder": {"path": "nowhere", "fps": 30,
                                               "focal_px": 500}}]), "is not a directory"),
    (_good(sequences=[{"name": "a", "video": {"path": "missing.mp4", "focal_px": 500}}]),
     "no such file"),
    (_good(sequences=[{"name": "a", "video": {"path": "img%03d.png", "focal_px": 500}}]),
     "img%03d.png'"),
    (_good(run={"cell_timeout_s": -1}), "'cell_timeout_s' must be > 0"),
    # said once: "'cell_timeout_s': 'cell_timeout_s' must be ... (got 0) (got 0.0)" before
    (_good(run={"cell_timeout_s": 0}), "run: 'cell_timeout_s' must be > 0, 'auto' or 'none' "
                                       "(got 0)\n"),
    (_good(run={"cell_timout_s": 5}), "did you mean 'cell_timeout_s'?"),
    (_good(sequences=[{"name": "../evil", "synthetic": short_scene()}]), "sequences[0].name"),
    (_good(segmenters=[{"saturated": {"s_min": 300}}]), "'s_min' must be <= 255 (got 300)"),
    (_good(segmenters=["saturate"]), "unknown segmenter 'saturate'; available: saturated"),
    (_good(models=["twopint"]), "unknown model 'twopint'; available: twopoint"),
    (_good(models=[{"twopoint": {"gap": "wide"}}]), "'gap'"),
    (_good(models=[{"twopoint": {"border": "maybe"}}]), "'border'"),
    (_good(models=[{"inverse-line": "fast"}]), "parameters must be a mapping"),
    (_good(metrics={"rank_by": "rte_medain"}), "did you mean 'rte_median'?"),
    (_good(metrics={"horizon_frames": -1}), "'horizon_frames' must be >= 1 (got -1)"),
    (_good(sequences=[{"name": "a", "seeds": [], "synthetic": short_scene()}]),
     "seeds: expected a non-empty list"),
    (_good(name="a/b"), "'name' must be"),
]


@pytest.mark.parametrize(("config", "message"), BAD_CONFIGS,
                         ids=[str(i) for i in range(len(BAD_CONFIGS))])
def test_bad_config_exits_2_with_one_clear_message(tmp_path: Path, capsys, config, message):
    path = tmp_path / "c.yaml"
    if isinstance(config, str):
        path.write_text(config)
    else:
        write_config(path, config)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err, err
    assert "Traceback" not in err and err.count("\n") == 1
    assert not out.exists()


def _folder_files(root: Path) -> None:
    import cv2

    (root / "imgs").mkdir()
    for k in range(3):
        cv2.imwrite(str(root / "imgs" / f"f{k}.png"), np.zeros((10, 10, 3), np.uint8))
    (root / "bin.csv").write_bytes(bytes(range(256)) * 2)
    (root / "cam.yaml").write_text("fx: -5\nfps: 30\n")


def _folder(**params):
    return _good(sequences=[{"name": "a", "folder": {"path": "imgs", "fps": 30, "focal_px": 500,
                                                     **params}}])


@pytest.mark.parametrize(("config", "message"), [
    (_folder(pattern="/etc/*"), "'pattern': must be a non-empty glob inside the folder"),
    (_folder(pattern="../../../*"), "without '..'"),
    (_folder(pattern=""), "'pattern': must be a non-empty glob"),
    (_folder(ground_truth="bin.csv"), "bin.csv: not a text CSV (UTF-8)"),
    (_folder(camera_file="cam.yaml", focal_px=None), "'focal_px' must be a number > 0"),
], ids=["absolute-pattern", "escaping-pattern", "empty-pattern", "binary-gt", "camera-file"])
def test_bad_inputs_on_disk_exit_2_with_one_line(tmp_path: Path, capsys, config, message):
    _folder_files(tmp_path)
    path = write_config(tmp_path / "c.yaml", config)
    code = main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(("damage", "message"), [
    ("binary-predictions", "not a text CSV (UTF-8)"),
    ("garbled-predictions", "missing columns"),
    ("header-only-predictions", "holds no predictions"),
    ("cut-predictions", "columns (a truncated or damaged file?)"),
    ("cut-parquet", "not a readable Parquet file"),
    ("empty-parquet", "holds no predictions"),
    ("bad-run-json", "run.json: metrics: 'horizon_frames' must be >= 1 (got -1)"),
    ("list-run-json", "is not a run record"),
])
def test_report_on_damaged_outputs_is_exit_2_with_one_line(tmp_path: Path, capsys, damage,
                                                           message):
    out = tmp_path / "out"
    assert main(["run", str(write_config(tmp_path / "c.yaml", _good())), "--out", str(out),
                 "--quiet", "--no-plots"]) == 0
    preds, record = out / "predictions.csv", out / "run.json"
    parquet = out / "predictions.parquet"
    if damage.endswith("-predictions"):
        parquet.unlink()  # the CSV is read where a run has no Parquet file
    if damage == "cut-parquet":
        parquet.write_bytes(parquet.read_bytes()[:-100])
    elif damage == "empty-parquet":
        from ttcbench._cell.parquet import write_predictions_parquet

        write_predictions_parquet(parquet, [])
    elif damage == "binary-predictions":
        preds.write_bytes(bytes(range(128, 256)) * 4)
    elif damage == "garbled-predictions":
        preds.write_text("a,b,c\n1,2\n")
    elif damage == "header-only-predictions":
        preds.write_text(preds.read_text().splitlines()[0] + "\n")
    elif damage == "cut-predictions":
        preds.write_text(preds.read_text()[:-40])
    elif damage == "bad-run-json":
        data = json.loads(record.read_text())
        record.write_text(json.dumps({**data, "metrics": {"horizon_frames": -1}}))
    else:
        record.write_text("[1]")
    capsys.readouterr()
    assert main(["report", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_bad_config_with_debug_shows_the_traceback(tmp_path: Path, capsys):
    path = write_config(tmp_path / "c.yaml", _good(models=["nope"]))
    assert main(["--debug", "run", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "Traceback" in capsys.readouterr().err


yaml_values = st.recursive(
    st.none() | st.booleans() | st.integers(-5, 300) | st.floats(allow_nan=True)
    | st.text(max_size=12),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["name", "sequences", "segmenters", "models", "synthetic", "folder",
                         "color", "inverse-line", "frames", "fps", "metrics", "x", "target"]),
        inner, max_size=4),
    max_leaves=20)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(yaml_values)
def test_fuzzed_config_documents_raise_only_config_errors(host, doc):
    with contextlib.suppress(ConfigError):
        parse_config(doc, host)


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=200))
def test_fuzzed_config_text_raises_only_config_errors(host, tmp_path: Path, text):
    path = tmp_path / "fuzz.yaml"
    path.write_text(text)
    with contextlib.suppress(ConfigError):
        load_config(path, host)


def test_memory_stays_flat_with_sequence_length():
    def peak(frames: int) -> int:
        src = SyntheticSource(frames=frames, width=64, height=48, focal_px=50,
                              motion={"speed_mps": 0.0})
        tracemalloc.start()
        segment_sequence(src, [Saturated(src.target)])
        _, top = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        return top

    short, long = peak(200), peak(4000)
    # frames are streamed: only the per-frame result arrays (~40 bytes a frame) grow
    assert long - short < 3800 * 200


def _cli(env, *args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ttcbench", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=300, check=False)


def test_import_failure_is_reported_and_isolated(fault_env):
    res = _cli(fault_env, "plugins")
    assert res.returncode == 0
    assert "ttcbench-fault-import (entry point 'fault-import')" in res.stdout
    assert "ModuleNotFoundError" in res.stdout
    assert "raises-midway" in res.stdout and "inverse-line" in res.stdout
    strict = _cli(fault_env, "--strict-plugins", "plugins")
    assert strict.returncode == 2 and "strict mode" in strict.stderr


def test_failing_plugins_leave_a_complete_leaderboard_for_the_rest(fault_env, tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "faults",
        "sequences": [{"name": "a", "seeds": [1, 2], "synthetic": short_scene(frames=30)}],
        "segmenters": ["saturated", "segmenter-raises", "nan-size"],
        "models": ["inverse-line", "twopoint", "raises-midway", "negative-ttc",
                   "wrong-type", "string-ttc"]})
    out = tmp_path / "out"
    res = _cli(fault_env, "run", str(cfg), "--out", str(out), "--workers", "1", "--no-plots",
               "--quiet")
    assert res.returncode == 1, res.stderr
    assert "failed" in res.stderr and "errors.log" in res.stderr
    with (out / "leaderboard.csv").open() as fh:
        board = {(r["segmenter"], r["model"]): r for r in csv.DictReader(fh)}
    for model in ("inverse-line", "twopoint"):
        row = board[("saturated", model)]
        assert row["status"] == "ok" and row["sequences"] == "2" and row["rte_median"]
    assert "divided by zero on frame 20" in board[("saturated", "raises-midway")]["status"]
    assert "model 'negative-ttc'" in board[("saturated", "negative-ttc")]["status"]
    assert "negative TTC" in board[("saturated", "negative-ttc")]["status"]
    assert "returned tuple" in board[("saturated", "wrong-type")]["status"]
    assert "ttc_frames='soon'" in board[("saturated", "string-ttc")]["status"]
    assert "out of memory on frame 10" in board[("segmenter-raises", "inverse-line")]["status"]
    assert "non-finite" in board[("nan-size", "inverse-line")]["status"]
    ok_ranks = sorted(int(r["rank"]) for r in board.values() if r["status"] == "ok")
    assert ok_ranks == [1, 2]
    log = (out / "errors.log").read_text()
    assert log.count("Traceback") == 2 * (4 + 6 + 6)  # per sequence: 4 models, 2 x 6 cells
    with (out / "predictions.csv").open() as fh:
        models = {r["model"] for r in csv.DictReader(fh)}
    assert models == {"inverse-line", "twopoint"}
    # rebuilding or merging the run keeps the failed rows' status (never 'ok')
    assert _cli(fault_env, "report", str(out)).returncode == 0
    merged = tmp_path / "merged"
    assert _cli(fault_env, "leaderboard", str(out), "--out", str(merged)).returncode == 0
    for folder in (out, merged):
        with (folder / "leaderboard.csv").open() as fh:
            again = {(r["segmenter"], r["model"]): r["status"] for r in csv.DictReader(fh)}
        assert again == {k: r["status"] for k, r in board.items()}, folder


def test_unreadable_and_odd_sized_frames_are_missing_not_fatal(tmp_path: Path, capsys):
    import cv2

    imgs = tmp_path / "imgs"
    imgs.mkdir()
    src = SyntheticSource(**short_scene(frames=12))
    for k, frame in enumerate(src.frames()):
        cv2.imwrite(str(imgs / f"f{k:02d}.png"), frame)
    (imgs / "f03.png").write_bytes(b"\x89PNG\r\n broken")
    cv2.imwrite(str(imgs / "f05.png"), np.zeros((10, 10, 3), np.uint8))
    cv2.imwrite(str(imgs / "f07.png"), np.zeros((240, 320), np.uint16))  # grey 16-bit
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "sequences": [{"name": "f", "folder": {
            "path": "imgs", "fps": 30, "focal_px": 250}, "target": {"color": "red"}}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    code = main(["run", str(cfg), "--out", str(tmp_path / "out"), "--workers", "1",
                 "--no-plots", "--quiet"])
    assert code == 0
    assert "2 of 12 frames unreadable or of another size" in capsys.readouterr().err
    with (tmp_path / "out" / "predictions.csv").open() as fh:
        detected = [r["detected"] for r in csv.DictReader(fh)]
    assert detected[3] == "0" and detected[5] == "0" and detected[7] == "0"
    assert detected.count("1") == 9


def test_yaml_is_loaded_safely(tmp_path: Path, host):
    path = tmp_path / "c.yaml"
    path.write_text("name: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError, match="YAML"):
        load_config(path, host)
    assert yaml.safe_load("a: 1") == {"a": 1}


@pytest.mark.parametrize("workers", ["1", "2"])
def test_bad_ground_truth_found_in_a_job_fails_only_its_sequence(tmp_path: Path, workers):
    from ttcbench._sources import SyntheticSource
    from ttcbench._synth import write_sequence

    for name in ("good", "bad"):
        write_sequence(SyntheticSource(frames=12, width=64, height=48, focal_px=50),
                       tmp_path / name)
    gt = tmp_path / "bad" / "gt.csv"
    rows = list(csv.reader(gt.open()))
    rows[4][rows[0].index("ttc_frames")] = "-3"  # found only when the job reads the truth
    with gt.open("w", newline="") as fh:
        csv.writer(fh).writerows(rows)
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": n, "folder": {"path": n, "fps": 30, "focal_px": 50,
                                             "ground_truth": f"{n}/gt.csv"}}
                      for n in ("good", "bad")]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--workers", workers, "--quiet",
                  "--no-plots")
    assert res.returncode == 1, res.stderr
    assert "Traceback" not in res.stderr and "worker process died" not in res.stderr
    with (out / "leaderboard.csv").open() as fh:
        row = next(csv.DictReader(fh))
    assert "failed on 1 of 2 sequences (bad: source 'folder'" in row["status"]
    assert "negative true TTC" in row["status"]
    with (out / "predictions.csv").open() as fh:
        assert {r["sequence"] for r in csv.DictReader(fh)} == {"good"}
