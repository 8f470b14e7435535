"""metrics.json, summary.txt and the CSVs' two kinds of empty: never (inf) and n/a (blank)."""

import csv
import json
import math
from pathlib import Path

import pytest

from ttcbench._files import fmt
from ttcbench._score.metrics import METRICS
from ttcbench._score.typed import metrics_document

from .conftest import run_cli, short_scene, write_config


def test_fmt_writes_inf_as_inf_and_nan_as_blank():
    assert fmt(math.inf) == "inf" and fmt(-math.inf) == "-inf"
    assert fmt(math.nan) == "" and fmt(None) == "" and fmt(0.1234567) == "0.123457"


def test_metrics_json_types_every_value_and_declares_every_metric():
    row = {"rank": 1.0, "rank_range": "1-2", "segmenter": "color", "model": "imm",
           "status": "ok", "rte_median": 0.03, "convergence_frames": math.inf,
           "rte_median_1_3s": math.nan, "rte_median_ci_lo": 0.01, "rte_median_ci_hi": 0.05}
    doc = metrics_document([row], "rte_median")
    json.dumps(doc, allow_nan=False)  # strict JSON: no NaN or Infinity tokens
    (out,) = doc["rows"]
    assert out["rank"] == 1 and out["rank_range"] == "1-2"
    assert out["metrics"]["rte_median"] == 0.03
    assert out["metrics"]["convergence_frames"] == "inf"  # never
    assert out["metrics"]["rte_median_1_3s"] is None  # not applicable
    assert out["intervals"] == {"rte_median": [0.01, 0.05]}
    assert set(doc["metrics"]) == {m.name for m in METRICS}
    assert doc["metrics"]["iou_median"]["higher_is_better"] is True


def test_a_run_writes_metrics_json_and_summary_txt_that_agree_with_the_csv(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "typed", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i, frames=30)}
                      for i in range(2)]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--no-plots")
    assert res.returncode == 0, res.stderr
    doc = json.loads((out / "metrics.json").read_text())
    with (out / "leaderboard.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["segmenter"], r["model"]) for r in rows] == \
        [(r["segmenter"], r["model"]) for r in doc["rows"]]
    for csv_row, row in zip(rows, doc["rows"], strict=True):
        for name, value in row["metrics"].items():
            text = csv_row[name]
            if value is None:
                assert text == "", name
            elif value == "inf":
                assert text == "inf", name
            else:
                assert float(text) == pytest.approx(value, rel=1e-5), name
    summary = (out / "summary.txt").read_text()
    assert summary.splitlines()[0] in res.stdout  # the same table as the terminal's
    assert max(map(len, summary.splitlines())) <= 100
