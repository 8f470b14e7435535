"""``ttcbench calibrate RUN...`` end to end, on a committed reference run and on one without dev."""

from __future__ import annotations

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
    # the file is a --params file: a run takes its factors (here one sequence of the suite)
    one = tmp_path / "one.yaml"
    one.write_text(yaml.safe_dump({**doc, "models": {"color/imm": doc["models"]["color/imm"]}}))
    run = tmp_path / "run"
    res = run_cli("run", "quick", "--params", str(one), "--sequences", "red-cylinder-s1",
                  "--segmenters", "color", "--models", "imm", "--out", str(run), "--quiet",
                  "--no-plots")
    assert res.returncode == 0, res.stderr
    import json
    record = json.loads((run / "run.json").read_text())
    ran = record["pair_params"]
    assert any(v.get("interval_scale_by_ttc") == doc["models"]["color/imm"]
               ["interval_scale_by_ttc"] for v in _flat(ran)), ran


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
