"""``ttcbench calibrate RUN...`` end to end, on a committed reference run and on one without dev."""

from __future__ import annotations

import json
import math
from pathlib import Path

import yaml

from .conftest import run_cli, short_scene, write_config

QUICK = Path(__file__).parents[1] / "results" / "quick"


def test_calibrate_writes_pair_scales_and_the_sound_cells_model_table(tmp_path):
    out = tmp_path / "cal.yaml"
    res = run_cli("calibrate", str(QUICK), "--out", str(out))
    assert res.returncode == 0, res.stderr
    doc = yaml.safe_load(out.read_text())
    scales = {k: v["interval_scale"] for k, v in doc["models"].items()}
    assert {"color/imm", "direct/imm"} <= set(scales)
    assert all(math.isfinite(v) and v > 0 for v in scales.values())
    table = out.with_suffix(".md").read_text()
    assert "interval_scale, sound cells" in table
    row = next(line for line in table.splitlines() if line.startswith("| imm |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert int(cells[5]) > 0 and float(cells[6]) > 0  # imm's sound frames and their scale
    by_ttc = [float(v) for v in cells[7].split("/")]  # and its factors by forecast time
    assert len(by_ttc) == 4 and all(v > 0 for v in by_ttc)
    for pair in doc["models"].values():
        assert len(pair["interval_scale_by_ttc"]) == 4
        assert all(v > 0 for v in pair["interval_scale_by_ttc"])


def test_factors_by_forecast_time_in_a_params_file_reach_the_run(tmp_path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "sequences": [{"name": "a", "synthetic": short_scene(frames=12)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    params = tmp_path / "cal.yaml"  # the form ttcbench calibrate writes
    factors = {"interval_scale": 1.5, "interval_scale_by_ttc": [3.0, 1.2, 0.9, 1.1]}
    params.write_text(yaml.safe_dump({"format": 1, "suite": "t", "metric": "interval_coverage",
                                      "segmenters": {},
                                      "models": {"saturated/inverse-line": factors}}))
    run = tmp_path / "run"
    res = run_cli("run", str(cfg), "--params", str(params), "--out", str(run), "--quiet",
                  "--no-plots")
    assert res.returncode == 0, res.stderr
    record = json.loads((run / "run.json").read_text())
    assert any(v.get("interval_scale_by_ttc") == factors["interval_scale_by_ttc"]
               for v in _flat(record["pair_params"])), record["pair_params"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(params.read_text().replace("0.9", "-0.9"))
    res = run_cli("run", str(cfg), "--params", str(bad), "--out", str(tmp_path / "r2"),
                  "--quiet", "--no-plots")
    assert res.returncode == 2 and "interval_scale_by_ttc" in res.stderr

def test_calibrate_refuses_a_run_without_dev_sequences_and_writes_nothing(tmp_path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "sequences": [{"name": "a", "synthetic": short_scene(frames=12)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    run = tmp_path / "run"
    assert run_cli("run", str(cfg), "--out", str(run), "--quiet", "--no-plots").returncode == 0
    out = tmp_path / "cal.yaml"
    res = run_cli("calibrate", str(run), "--out", str(out))
    assert res.returncode == 2
    assert "no dev sequences" in res.stderr and "split: dev" in res.stderr
    assert not out.exists() and not out.with_suffix(".md").exists()


def _flat(tree):
    """Every dict in a nested record."""
    if isinstance(tree, dict):
        yield tree
        for v in tree.values():
            yield from _flat(v)
    elif isinstance(tree, list):
        for v in tree:
            yield from _flat(v)
