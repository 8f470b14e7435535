import csv
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from ttcbench._api.host import load_plugins
from ttcbench._finished.rebuild import rebuild
from ttcbench._run.options import ExecOptions
from ttcbench._run.resolve import parse_config
from ttcbench._run.runner import run

from .conftest import short_scene


def _config(host, models, n_seq=2, **over):
    data = {"name": "t", "segmenters": ["saturated"], "models": models,
            "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i, frames=30)}
                          for i in range(n_seq)]}
    data.update(over)
    return parse_config(data, host)


@pytest.fixture(scope="module")
def faulty_host():
    ep = metadata.EntryPoint(name="faulty", value="tests.plugins.inprocess.faulty",
                             group="ttcbench")
    return load_plugins(strict=True, entry_points=[*metadata.entry_points(group="ttcbench"), ep])


def test_a_failing_plugin_fails_only_its_cells(faulty_host, tmp_path: Path):
    cfg = _config(faulty_host, ["inverse-line", "crashes", "negative"])
    res = run(cfg, tmp_path, ExecOptions(plots=False))
    failed = {f.key for f in res.failures}
    assert failed == {(s, "saturated", m) for s in ("s0", "s1") for m in ("crashes", "negative")}
    assert {k for k in res.cells} == {("s0", "saturated", "inverse-line"),
                                      ("s1", "saturated", "inverse-line")}
    with (tmp_path / "leaderboard.csv").open() as fh:
        board = {r["model"]: r for r in csv.DictReader(fh)}
    assert board["inverse-line"]["status"] == "ok" and board["inverse-line"]["rank"] == "1"
    assert "boom on frame 15" in board["crashes"]["status"]
    assert "negative TTC" in board["negative"]["status"]
    log = (tmp_path / "errors.log").read_text()
    assert "RuntimeError: boom on frame 15" in log and "Traceback" in log


def test_report_rebuilds_the_same_tables(host, tmp_path: Path):
    run(_config(host, ["inverse-line", "twopoint"]), tmp_path, ExecOptions(plots=False))
    before = {n: (tmp_path / n).read_text() for n in ("leaderboard.csv", "per_sequence.csv",
                                                      "leaderboard.md")}
    for name in before:
        (tmp_path / name).unlink()
    rebuild(tmp_path)
    for name, text in before.items():
        assert (tmp_path / name).read_text() == text, name
    plots = {p.name for p in (tmp_path / "plots").glob("*.png")}
    assert {"s0__saturated.png", "s1__saturated.png", "rte_vs_lead.png", "leaderboard.png"} <= plots


def test_report_rewrites_a_stale_run_json_and_keeps_the_jobs_notes(host, tmp_path: Path):
    """rebuild kept run.json as it was: its ranking metric and notes described the old board."""
    import json

    run(_config(host, ["inverse-line", "twopoint"]), tmp_path, ExecOptions(plots=False))
    path = tmp_path / "run.json"
    record = json.loads(path.read_text())
    fresh = record["ranked_by"]
    record.update(ranked_by="stale_metric", notes=["a job's note", *record["notes"]])
    path.write_text(json.dumps(record))
    rebuild(tmp_path)
    again = json.loads(path.read_text())
    assert again["ranked_by"] == fresh
    assert again["notes"][0] == "a job's note" and len(again["notes"]) == len(record["notes"])


def test_seeds_expand_into_sequences(host):
    cfg = parse_config({"name": "t", "segmenters": ["saturated"], "models": ["inverse-line"],
                        "sequences": [{"name": "a", "seeds": [3, 4],
                                       "synthetic": short_scene()}]}, host)
    assert [s.name for s in cfg.sequences] == ["a-s3", "a-s4"]
    assert [s.source.params.seed for s in cfg.sequences] == [3, 4]


def test_report_never_rewrites_costs(host, tmp_path: Path):
    """Costs are read from timings.csv as they are, so repeated reports cannot drift.

    0.1 us is a mean that re-averaging changes in its last digits (np.full(30, 0.1).mean()
    != 0.1), which made the leaderboard of a rebuilt run differ from the original.
    """
    run(_config(host, ["inverse-line"]), tmp_path, ExecOptions(plots=False))
    timings = tmp_path / "timings.csv"
    lines = timings.read_text().splitlines()
    head = lines[0].split(",")
    rows = [dict(zip(head, line.split(","), strict=True)) for line in lines[1:]]
    for r in rows:
        r["seg_us_mean"] = r["model_us_mean"] = "0.1"
    timings.write_text("\n".join([",".join(head), *(",".join(r[c] for c in head)
                                                    for r in rows)]) + "\n")
    text = timings.read_text()
    rebuild(tmp_path, plots="none")
    first = (tmp_path / "leaderboard.csv").read_text()
    rebuild(tmp_path, plots="none")
    assert timings.read_text() == text
    assert (tmp_path / "leaderboard.csv").read_text() == first


def test_a_run_draws_the_measured_boxes_on_three_frames(host, tmp_path: Path):
    import cv2

    run(_config(host, ["inverse-line"], n_seq=1), tmp_path)
    img = cv2.imread(str(tmp_path / "plots" / "s0__saturated__boxes.jpg"))
    # three 320 x 240 frames side by side (2 px apart), each under a band with its label,
    # the box drawn in green
    assert 250 < img.shape[0] < 280 and img.shape[1] == 3 * 322
    green = (img[..., 1].astype(int) - np.maximum(img[..., 0], img[..., 2]) > 80)
    assert green.sum() > 50


def test_system_exit_in_a_plugin_fails_only_its_cells(tmp_path: Path):
    ep = metadata.EntryPoint(name="exits", value="tests.plugins.inprocess.exits",
                             group="ttcbench")
    host = load_plugins(strict=True,
                        entry_points=[*metadata.entry_points(group="ttcbench"), ep])
    cfg = parse_config({"name": "t", "segmenters": ["saturated", "exits-segmenter"],
                        "models": ["inverse-line", "exits-model"],
                        "sequences": [{"name": "s0", "synthetic": short_scene(frames=20)}]},
                       host)
    res = run(cfg, tmp_path, ExecOptions(plots=False))
    failed = {(f.key.segmenter, f.key.model): f.message for f in res.failures}
    assert failed[("saturated", "exits-model")] == "SystemExit: 3"
    assert "segmenter gave up" in failed[("exits-segmenter", "inverse-line")]
    assert set(res.cells) == {("s0", "saturated", "inverse-line")}
    assert "SystemExit" in (tmp_path / "errors.log").read_text()


def test_a_segmenter_that_finds_nothing_is_noted(host, tmp_path: Path):
    import json

    cfg = _config(host, ["inverse-line"], n_seq=1, segmenters=[{"saturated": {"s_min": 255}}])
    res = run(cfg, tmp_path, ExecOptions(plots=False))
    assert any("segmenter 'saturated' detected nothing in any frame" in n for n in res.notes)
    assert "detected nothing" in " ".join(json.loads((tmp_path / "run.json").read_text())["notes"])


def test_a_failing_policy_fails_only_its_rows(faulty_host, tmp_path: Path):
    cfg = _config(faulty_host, ["inverse-line"],
                  policies=["always", "policy-crashes", "maybe"])
    run(cfg, tmp_path, ExecOptions(plots=False))
    with (tmp_path / "warnings.csv").open() as fh:
        rows = {r["policy"]: r for r in csv.DictReader(fh)}
    assert set(rows) == {"always", "policy-crashes", "maybe"}
    assert rows["always"]["status"] == "ok"
    assert int(rows["always"]["alarm_onsets"]) == 2  # one onset per sequence
    assert "policy 'policy-crashes' on s0/saturated/inverse-line failed on frame 9" in \
        rows["policy-crashes"]["status"]
    assert "RuntimeError: policy boom" in rows["policy-crashes"]["status"]
    assert "returned 'maybe' on frame 0; expected a bool" in rows["maybe"]["status"]
    assert rows["maybe"]["false_alarms"] == ""  # no numbers for a failed policy
    # the leaderboard's warning columns are the first policy's
    with (tmp_path / "leaderboard.csv").open() as fh:
        board = next(csv.DictReader(fh))
    assert board["alarm_onsets"] == "2"


def test_report_rebuilds_the_warnings_and_intervals(host, tmp_path: Path):
    pytest.importorskip("ttcbench_policies")
    run(_config(host, ["inverse-kalman"], segmenters=["color"],
                policies=["threshold", {"probabilistic": {"p": 0.8}}]), tmp_path,
        ExecOptions(plots=False))
    names = ("warnings.csv", "warnings.md", "leaderboard.csv", "per_sequence.csv")
    before = {n: (tmp_path / n).read_text() for n in names}
    for name in names:
        (tmp_path / name).unlink()
    rebuild(tmp_path)
    for name, text in before.items():
        assert (tmp_path / name).read_text() == text, name
    with (tmp_path / "predictions.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert {"ttc_lo", "ttc_hi", "collision_frame_lo", "collision_frame_hi",
            "interval_level"} <= set(rows[0])
    his = [r["ttc_hi"] for r in rows if r["ttc_hi"]]
    assert his and all(float(r["ttc_lo"]) <= float(r["ttc_frames_pred"]) <= float(r["ttc_hi"])
                       for r in rows if r["ttc_lo"] and r["ttc_frames_pred"])
    with (tmp_path / "leaderboard.csv").open() as fh:
        board = next(csv.DictReader(fh))
    assert 0.0 <= float(board["interval_coverage"]) <= 1.0
    assert float(board["interval_level"]) == 0.9


@pytest.mark.parametrize(("how", "says"), [
    ("os-exit", "policy 'misbehaves' ended its process (exit code 7)"),
    ("hang", "policy 'misbehaves' did not finish within 2 s (stopped)"),
    ("exit-decide", "failed on frame 0: called sys.exit(3)"),
    # Policy.__init__ resets: a reset that fails is a policy that cannot be built
    ("exit-reset", "policy 'misbehaves' could not be built: called sys.exit(5)"),
    ("raise-reset", "policy 'misbehaves' could not be built: KeyError: 'state'"),
    ("exit-init", "policy 'misbehaves' could not be built: called sys.exit(6)"),
    ("raise-init", "policy 'misbehaves' could not be built: RuntimeError: cannot start"),
])
def test_a_policy_that_exits_hangs_or_raises_anywhere_fails_only_its_rows(
        faulty_host, tmp_path: Path, monkeypatch, capfd, how, says):
    from ttcbench._score import policies

    monkeypatch.setattr(policies, "policy_timeout_s", lambda cells: 2.0)
    cfg = _config(faulty_host, ["inverse-line"],
                  policies=["always", {"misbehaves": {"how": how}}])
    run(cfg, tmp_path, ExecOptions(plots=False))  # returns: the run is not ended or hung
    with (tmp_path / "warnings.csv").open() as fh:
        rows = {r["policy"]: r for r in csv.DictReader(fh)}
    assert rows["always"]["status"] == "ok"
    assert says in rows["misbehaves"]["status"], rows["misbehaves"]["status"]


def test_a_policy_that_prints_does_not_write_to_stdout(faulty_host, tmp_path: Path, capfd):
    cfg = _config(faulty_host, ["inverse-line"], policies=[{"misbehaves": {"how": "print"}}])
    run(cfg, tmp_path, ExecOptions(plots=False))
    out, err = capfd.readouterr()
    assert "policy chatter" not in out and "policy chatter" in err
