"""``ttcbench leaderboard RUN_DIR... --out DIR``: one board from runs made on the same suite.

This is how a plugin package submits its numbers: run the reference suite's config with the
plugin (and, if wanted, a few reference rows), then merge that run with the reference run.
The runs must be on the same suite (:func:`ttcbench._finished.comparable.check_same_suite`). A
segmenter x model row that two runs both have, with the same plugins and parameters, is taken
from the first run that has it; a label that means other parameters (or another plugin) in a
later run is suffixed with that run's folder name (``inverse-kalman[my-run]``). Every row
keeps where it came from: the run folder, its date and the distributions (with versions) of
its segmenter and model.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from ttcbench._cell import Cell, CellKey
from ttcbench._finished.comparable import check_same_suite
from ttcbench._finished.load import PREDICTION_FILES, LoadedRun, load_run, recorded_policies
from ttcbench._record import Failure, PluginEntry, RunRecord, read_record
from ttcbench._report.publish import Publication, publish
from ttcbench._score.board import Board
from ttcbench.errors import DataError

__all__ = ["merge_runs"]


def _entries_of(run: LoadedRun, kind: str) -> list[PluginEntry]:
    return run.record.segmenters if kind == "segmenters" else run.record.models


def _dists(run: LoadedRun, kind: str) -> dict[str, str]:
    return {e.label: f"{e.distribution} {e.version}" for e in _entries_of(run, kind)}


def _specs(run: LoadedRun, kind: str) -> dict[str, Any]:
    return {e.label: (e.plugin, e.params) for e in _entries_of(run, kind)}


def _relabel(runs: Sequence[LoadedRun]) -> list[LoadedRun]:
    """Runs whose labels mean one plugin and parameters across all of them."""
    seen: dict[tuple[str, str], Any] = {}
    out = []
    for run in runs:
        rename: dict[tuple[str, str], str] = {}
        for kind in ("segmenters", "models"):
            for label, spec in _specs(run, kind).items():
                if seen.setdefault((kind, label), spec) != spec:
                    rename[(kind, label)] = f"{label}[{run.path.name}]"
        if not rename:
            out.append(run)
            continue
        def new(kind: str, label: str, rename: dict[tuple[str, str], str] = rename) -> str:
            return rename.get((kind, label), label)
        cells = {}
        for key, cell in run.cells.items():
            k = CellKey(key.sequence, new("segmenters", key.segmenter), new("models", key.model))
            cells[k] = replace(cell, key=k)
        update: dict[str, Any] = {
            kind: [e.model_copy(update={"label": new(kind, e.label)})
                   for e in _entries_of(run, kind)] for kind in ("segmenters", "models")}
        update["failed"] = [Failure(segmenter=new("segmenters", seg), model=new("models", model),
                                    status=status)
                            for (seg, model), status in run.record.failures().items()]
        out.append(LoadedRun(run.path, run.record.model_copy(update=update), cells, run.options,
                             [new("segmenters", s) for s in run.segmenters],
                             [new("models", m) for m in run.models]))
    return out


def merge_runs(paths: Sequence[Path], out: Path) -> Board:
    """Merge the runs in ``paths`` into ``out``; returns the merged leaderboard."""
    if not paths:
        raise DataError("no run folders to merge")
    if any(Path(p).resolve() == out.resolve() for p in paths):
        raise DataError(f"--out '{out}' is one of the runs being merged")
    _refuse_a_run_folder(out)
    runs = [load_run(Path(p)) for p in paths]
    for other in runs[1:]:
        check_same_suite(runs[0], other)
    runs = _relabel(runs)
    cells: dict[CellKey, Cell] = {}
    owner: dict[tuple[str, str], LoadedRun] = {}
    provenance: dict[tuple[str, str], dict[str, Any]] = {}
    segs: list[str] = []
    models: list[str] = []
    failed: dict[tuple[str, str], str] = {}
    for run in runs:
        for pair, status in run.record.failures().items():
            if owner.get(pair, run) is run:  # a pair of another run keeps its own status
                failed.setdefault(pair, status)
        seg_d, model_d = _dists(run, "segmenters"), _dists(run, "models")
        skipped = set()
        for key, cell in run.cells.items():
            pair = (key.segmenter, key.model)
            if owner.setdefault(pair, run) is not run:
                skipped.add(pair)
                continue
            cells[key] = cell
            provenance[pair] = {"run": str(run.path), "created": run.record.created,
                                "segmenter_distribution": seg_d.get(key.segmenter, ""),
                                "model_distribution": model_d.get(key.model, "")}
        segs += [s for s in run.segmenters if s not in segs]
        models += [m for m in run.models if m not in models]
        for seg, model in sorted(skipped):
            print(f"ttcbench: note: {seg} / {model} of '{run.path}' is also in "
                  f"'{owner[(seg, model)].path}': kept that one", file=sys.stderr)
    from ttcbench._run.outdir import OutputFolder

    with OutputFolder(out):  # the run's lock: never written while a run holds it
        return _write_merged(out, runs, cells, segs, models, failed, provenance)


def _refuse_a_run_folder(out: Path) -> None:
    """``--out`` must be a new folder or an earlier merged board, never a run's folder."""
    record = out / "run.json"
    if not record.is_file():
        if (out / "cells").is_dir() or any((out / n).is_file() for n in PREDICTION_FILES):
            raise DataError(f"--out '{out}' holds a run's results; give a new folder")
        return
    try:
        merged = read_record(record).merged_from is not None
    except DataError:
        merged = False
    if not merged:
        raise DataError(f"--out '{out}' holds a run (its run.json); give a new folder or an "
                        "earlier merged board")


def _write_merged(out: Path, runs: Sequence[LoadedRun], cells: dict[CellKey, Cell],
                  segs: list[str], models: list[str], failed: dict[tuple[str, str], str],
                  provenance: dict[tuple[str, str], dict[str, Any]]) -> Board:
    base = runs[0]

    def record(board: Board) -> RunRecord:
        return RunRecord(
            name=base.record.name or "merged", merged_from=[str(r.path) for r in runs],
            description=base.record.description, sequences=base.record.sequences,
            segmenters=_entries(runs, "segmenters", segs),
            models=_entries(runs, "models", models), policies=base.record.policies,
            metrics=base.options.model_dump(mode="json"), ranked_by=board.ranked_by,
            notes=list(board.notes),
            failed=[Failure(segmenter=seg, model=model, status=status)
                    for (seg, model), status in failed.items()])

    return publish(out, Publication(
        cells=cells, options=base.options, segmenters=segs, models=models, record=record,
        plots="summary", failed=failed, policies=recorded_policies(base.record),
        provenance=provenance, recover="the merged runs are unchanged: merge them again"))


def _entries(runs: Sequence[LoadedRun], kind: str, labels: Sequence[str]) -> list[PluginEntry]:
    found: dict[str, PluginEntry] = {}
    for run in runs:
        for e in _entries_of(run, kind):
            found.setdefault(e.label, e)
    return [found.get(label, PluginEntry(plugin=label, label=label)) for label in labels]
