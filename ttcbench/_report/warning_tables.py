"""The warnings tables: each policy's warning metrics per segmenter x model and per sequence.

``warnings.csv`` / ``warnings.md`` rank policy x segmenter x model rows by missed warnings,
then false alarms, then lead time; ``warnings_per_sequence.csv`` has the same metrics per
cell, and ``warnings.md`` ends with the warning onsets and missed warnings of each policy per
scenario (summed over seeds, segmenters and models), where a policy shows what it is for.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ttcbench._cell import Cell, Cells
from ttcbench._files import atomic_write_text, write_csv
from ttcbench._report.display import format_value
from ttcbench._report.tables import markdown
from ttcbench._score import grid
from ttcbench._score.metrics import MetricsOptions, Scores, metric, shown_in
from ttcbench._score.policies import Warnings

__all__ = ["WARNING_KEYS", "build_warnings", "build_warnings_per_sequence",
           "write_warnings"]

WARNING_KEYS = ("policy", "segmenter", "model", "sequences", "status")
_PER_SEQUENCE_KEYS = ("policy", "sequence", "scenario", "segmenter", "model")


def _row(cells: Sequence[Cell], options: MetricsOptions, warn: Warnings | None,
         **keys: Any) -> dict[str, Any]:
    row: dict[str, Any] = dict(keys)
    if warn is not None:
        scores = Scores(cells, options, [warn[c.key] for c in cells])
        row.update({name: metric(name).compute(scores) for name in shown_in("warnings")})
    return row


def build_warnings(cells: Cells, options: MetricsOptions, segmenters: Sequence[str],
                   models: Sequence[str], warn: Mapping[str, Warnings],
                   policies: Sequence[str],
                   failed: Mapping[str, str] | None = None) -> list[dict[str, Any]]:
    """One row per policy x segmenter x model: the warning metrics over its sequences.

    Rows are ordered by missed warnings, then false alarms, then longer lead time; a pair
    whose median TTC error is :data:`UNRELIABLE_RTE` or more comes after the pairs that
    forecast (its status says so: a broken measurement 'warns' from frame 0 and would top
    the table); a failed policy's rows come last with its message as status.
    """
    rows: list[dict[str, Any]] = []
    failed = failed or {}
    wrong = {(seg, model): _ttc_error(grid.row(cells, seg, model), options)
             for seg in segmenters for model in models}
    for policy in policies:
        for seg in segmenters:
            for model in models:
                mine = grid.row(cells, seg, model)
                if not mine:
                    continue
                status = failed.get(policy, "ok")
                err = wrong[(seg, model)]
                if status == "ok" and err >= UNRELIABLE_RTE:
                    status = (f"median TTC error {format_value('rte_median', err)}: its "
                              "warnings are not forecasts "
                              "(listed after the pairs that forecast)")
                rows.append(_row(mine, options, warn.get(policy), policy=policy,
                                 segmenter=seg, model=model, sequences=len(mine),
                                 status=status))

    def order(row: dict[str, Any]) -> tuple[float, ...]:
        def num(key: str, sign: float = 1.0) -> float:
            v = float(row.get(key, math.nan))
            return math.inf if math.isnan(v) else sign * v
        # a failed policy last; a pair whose TTC is wrong by half or more (a failed
        # measurement: it 'warns' from frame 0) after the pairs that forecast
        return (float(row["policy"] in failed), float(row["status"] != "ok"),
                num("missed_warnings"), num("false_alarms"),
                num("warn_lead_median_s", -1.0))

    return sorted(rows, key=order)


#: a pair whose median TTC error is at least this is not forecasting: its warnings are noise
UNRELIABLE_RTE = 0.5


def _ttc_error(cells: Sequence[Cell], options: MetricsOptions) -> float:
    """The pair's median relative TTC error (nan: nothing scored, which is not flagged)."""
    if not cells:
        return math.nan
    return float(metric("rte_median").compute(Scores(cells, options)))


def build_warnings_per_sequence(cells: Cells, options: MetricsOptions,
                                warn: Mapping[str, Warnings],
                                policies: Sequence[str]) -> list[dict[str, Any]]:
    """One row per policy x cell (the policies that ran)."""
    return [_row([c], options, warn[p], policy=p, sequence=k.sequence,
                 scenario=c.meta.scenario, segmenter=k.segmenter, model=k.model)
            for p in policies if p in warn for k, c in cells.items()]


def _by_scenario(per_sequence: Sequence[Mapping[str, Any]], policies: Sequence[str]) -> str:
    scenarios = list(dict.fromkeys(str(r["scenario"]) for r in per_sequence))
    shown = [p for p in policies if any(r["policy"] == p for r in per_sequence)]
    if not scenarios or not shown:
        return ""
    lines = ["Warning onsets [missed warnings] per scenario, summed over its seeds and every "
             "segmenter x model (onsets on a scenario without contact are false alarms).", "",
             "| scenario | " + " | ".join(shown) + " |", "|---|" + "---|" * len(shown)]
    for scen in scenarios:
        texts = []
        for p in shown:
            mine = [r for r in per_sequence if r["policy"] == p and r["scenario"] == scen]
            onsets = int(sum(r["alarm_onsets"] for r in mine))
            missed = int(sum(r["missed_warnings"] for r in mine))
            texts.append(f"{onsets}" + (f" [{missed}]" if missed else ""))
        lines.append(f"| {scen} | " + " | ".join(texts) + " |")
    return "\n".join(lines) + "\n"


def write_warnings(out_dir: Path, rows: Sequence[Mapping[str, Any]],
                   per_sequence: Sequence[Mapping[str, Any]], policies: Sequence[str]) -> None:
    """Write warnings.csv, warnings.md and warnings_per_sequence.csv."""
    cols = (*WARNING_KEYS, *shown_in("warnings"))
    write_csv(out_dir / "warnings.csv", cols, ([r.get(c) for c in cols] for r in rows))
    seq_cols = (*_PER_SEQUENCE_KEYS, *shown_in("warnings"))
    write_csv(out_dir / "warnings_per_sequence.csv", seq_cols,
              ([r.get(c) for c in seq_cols] for r in per_sequence))
    text = markdown(rows, ("policy", "segmenter", "model", *shown_in("warnings")))
    scenarios = _by_scenario(per_sequence, policies)
    atomic_write_text(out_dir / "warnings.md", text + ("\n" + scenarios if scenarios else ""))
