"""The paper claim table (docs/method.md) is computed from the reference run at build time."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _hook():
    spec = importlib.util.spec_from_file_location("claims_hook",
                                                  ROOT / "docs" / "hooks" / "claims.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_method_page_holds_the_claim_table_of_the_paper_run():
    """The table was lost once when the README moved to docs/: its marker must stay."""
    assert "<!-- claims results/paper -->" in (ROOT / "docs" / "method.md").read_text()
    assert "docs/hooks/claims.py" in (ROOT / "mkdocs.yml").read_text()
    rows = _hook().claim_rows(ROOT / "results" / "paper")
    assert len(rows) == 6
    for claim, where, measured, verdict in rows:
        assert claim and where and verdict
        assert "red-cylinder" in measured and "green-sphere" in measured


def test_a_verdict_follows_the_numbers_of_the_run(tmp_path: Path):
    """Edit the reference's convergence: the verdict the table prints turns."""
    import csv

    run = tmp_path / "paper"
    run.mkdir()
    shutil.copy(ROOT / "results" / "paper" / "per_sequence.csv", run / "per_sequence.csv")
    hook = _hook()
    with (run / "per_sequence.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        if (r["segmenter"], r["model"]) == ("color", "scalar-kalman"):
            r["filter_settle_frames"] = "25"
    with (run / "per_sequence.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    verdicts = {claim: verdict for claim, _, _, verdict in hook.claim_rows(run)}
    assert verdicts["the filter converges in a little less than 10 frames (about 0.3 s)"] \
        .startswith("does not hold")
    with pytest.raises(FileNotFoundError):
        hook.claim_rows(tmp_path / "nowhere")


def test_the_performance_page_reads_its_table_from_the_bench_results():
    """The speed table was copied by hand and went stale; it is computed from bench.csv."""
    assert "<!-- bench results/bench/bench.csv -->" in (ROOT / "docs" / "performance.md"
                                                        ).read_text()
    spec = importlib.util.spec_from_file_location("bench_hook",
                                                  ROOT / "docs" / "hooks" / "bench.py")
    assert spec and spec.loader
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    table = hook.bench_table(ROOT / "results" / "bench" / "bench.csv")
    assert "| framework overhead | color x " in table and "live" not in table
