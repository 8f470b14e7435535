"""``ttcbench tune CONFIG``: tune every pair of a config on its dev split, check on its test.

Writes into the output folder: ``study.db`` (the Optuna studies: a tune resumes from it),
``tuned.yaml`` (the chosen parameters, for ``ttcbench run CONFIG --params tuned.yaml``),
``tune.csv`` and ``tune.md`` (per pair: the metric with default and tuned parameters, on dev
and on test, with the trials, the pruned trials and the wall time) and ``tune.json`` (what was
tuned: the config, the budget, the seed). The protocol is :mod:`ttcbench._tune.study`'s.
"""

from __future__ import annotations

import contextlib
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ttcbench._files import atomic_write_text, write_csv, write_json
from ttcbench._run.pool import WorkerPool
from ttcbench._run.resolve import PluginSpec, RunConfig, SequenceSpec
from ttcbench._score.leaderboard import ranking_metric
from ttcbench._score.metrics import aggregate
from ttcbench._tune.evaluate import Evaluator, with_params
from ttcbench._tune.study import StudyResult, model_stage, run_study, segmenter_stage, storage_url
from ttcbench.calibration import IntervalScales
from ttcbench.errors import ConfigError, DataError

__all__ = ["TUNED_FORMAT", "PairResult", "TuneResult", "tune"]

#: the format of ``tuned.yaml``
TUNED_FORMAT = 1
_COLUMNS = ("segmenter", "model", "metric", "default_dev", "tuned_dev", "default_test",
            "tuned_test", "segmenter_trials", "model_trials", "pruned", "seconds",
            "interval_scale", "coverage_default_dev", "coverage_tuned_dev",
            "coverage_default_test", "coverage_tuned_test", "params")


@dataclass
class PairResult:
    """One pair's tune: its scores with default and tuned parameters on dev and test."""

    segmenter: str
    model: str
    default_dev: float
    tuned_dev: float
    default_test: float
    tuned_test: float
    seg_study: StudyResult
    model_study: StudyResult
    #: the split-conformal interval_scale on dev (nan: too few frames with an interval)
    interval_scale: float = math.nan
    #: its factors by forecast time (interval_scale_by_ttc)
    interval_scale_by_ttc: tuple[float, ...] = ()
    #: interval coverage on dev and test: (default, tuned and calibrated)
    coverage_dev: tuple[float, float] = (math.nan, math.nan)
    coverage_test: tuple[float, float] = (math.nan, math.nan)

    def params(self) -> dict[str, Any]:
        """The pair's model parameters as tuned, with its calibration."""
        extra = {} if math.isnan(self.interval_scale) else {
            "interval_scale": round(self.interval_scale, 4),
            "interval_scale_by_ttc": [round(v, 4) for v in self.interval_scale_by_ttc]}
        return {**self.model_study.best_params, **extra}

    def row(self, metric: str) -> dict[str, Any]:
        """The pair's row of ``tune.csv``."""
        return {"segmenter": self.segmenter, "model": self.model, "metric": metric,
                "default_dev": self.default_dev, "tuned_dev": self.tuned_dev,
                "default_test": self.default_test, "tuned_test": self.tuned_test,
                "segmenter_trials": self.seg_study.trials, "model_trials": self.model_study.trials,
                "pruned": self.seg_study.pruned + self.model_study.pruned,
                "seconds": round(self.seg_study.seconds + self.model_study.seconds, 1),
                "interval_scale": self.interval_scale,
                "coverage_default_dev": self.coverage_dev[0],
                "coverage_tuned_dev": self.coverage_dev[1],
                "coverage_default_test": self.coverage_test[0],
                "coverage_tuned_test": self.coverage_test[1],
                "params": json.dumps({**self.seg_study.best_params, **self.params()},
                                     sort_keys=True)}


@dataclass
class TuneResult:
    """A finished tune: the metric, the pairs, the notes (plugins tuned over nothing)."""

    metric: str
    pairs: list[PairResult]
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0


def _split(config: RunConfig, name: str) -> list[SequenceSpec]:
    return [s for s in config.sequences if s.meta.split == name]


def _metric(ev: Evaluator, config: RunConfig) -> tuple[str, str | None]:
    """The ranking metric on dev (the board's fallback when it says nothing there)."""
    cells = {}
    for seg in config.segmenters:
        cells.update(ev.cells(seg, config.models))
    rows = [{"segmenter": s.label, "model": m.label, "status": "ok",
             **aggregate([c for k, c in cells.items() if (k.segmenter, k.model)
                          == (s.label, m.label)], config.metrics)}
            for s in config.segmenters for m in config.models]
    by, note = ranking_metric(rows, config.metrics.rank_by)
    if by is None:
        raise DataError(f"the dev split scores nothing: {note}; a tune needs dev sequences "
                        "with ground truth")
    return by, note


def tune(config: RunConfig, out_dir: Path, *, trials: int, seed: int = 0, workers: int = 0,
         command: str = "", on_trial: Callable[[str], None] | None = None) -> TuneResult:
    """Tune every pair of ``config`` on its dev sequences; write the outputs to ``out_dir``."""
    t0 = time.perf_counter()
    dev, test = _split(config, "dev"), _split(config, "test")
    if not dev:
        raise ConfigError(f"config '{config.name}' has no dev sequences: a tune chooses "
                          "parameters on the dev split only (mark sequences 'split: dev', or "
                          "a seeded entry's seeds 'split: {dev: [1]}')")
    _begin(out_dir, config, seed)
    size = min(workers, max(len(dev), len(test)))
    with contextlib.ExitStack() as stack:
        pool = stack.enter_context(WorkerPool(size)) if size > 0 else None
        ev = Evaluator(dev, config, config.metrics.rank_by, out_dir / "cache", pool)
        result = _tune(ev, config, dev, test, trials, seed, storage_url(out_dir), on_trial)
    result.seconds = time.perf_counter() - t0
    _write(out_dir, config, result, trials, seed, command)
    return result


def _tune(ev: Evaluator, config: RunConfig, dev: list[SequenceSpec], test: list[SequenceSpec],
          trials: int, seed: int, storage: str,
          on_trial: Callable[[str], None] | None) -> TuneResult:
    """The two stages of :mod:`ttcbench._tune.study`, then every pair scored on dev and test."""
    ev.metric, why = _metric(ev, config)
    notes = [why] if why else []
    segs = {}
    for i, seg in enumerate(config.segmenters):
        res = run_study(segmenter_stage(ev, seg, config.models), dev, trials, seed + i, storage,
                        _told(on_trial, seg.label))
        if not res.space:
            notes.append(f"segmenter '{seg.label}' declares no search space: tuned over "
                         "nothing (its parameters as configured)")
        segs[seg.label] = (with_params(seg, res.best_params), res)
    pairs = []
    for j, (label, (seg, seg_res)) in enumerate(segs.items()):
        for k, model in enumerate(config.models):
            res = run_study(model_stage(ev, seg, model), dev, trials,
                            seed + 1000 * (j + 1) + k, storage,
                            _told(on_trial, f"{label}/{model.label}"))
            if not res.space and j == 0:
                notes.append(f"model '{model.label}' declares no search space: tuned over "
                             "nothing (its parameters as configured)")
            pairs.append(_pair(ev, config, test, config.segmenters[j], seg, model,
                               with_params(model, res.best_params), seg_res, res))
    return TuneResult(ev.metric, pairs, notes)


def _told(on_trial: Callable[[str], None] | None, name: str) -> Callable[[], None] | None:
    """``on_trial`` bound to the study's name (None: nobody listens)."""
    return None if on_trial is None else (lambda: on_trial(name))


def _pair(ev: Evaluator, config: RunConfig, test: list[SequenceSpec], seg0: PluginSpec[Any],
          seg: PluginSpec[Any], model0: PluginSpec[Any], model: PluginSpec[Any],
          seg_res: StudyResult, model_res: StudyResult) -> PairResult:
    """Score the pair with default and tuned parameters on dev and test; calibrate on dev.

    The calibration (:mod:`ttcbench.calibration`) is computed on the tuned pair's dev cells
    and checked on its test cells, with the tuned parameters.
    """
    def cells(seqs: list[SequenceSpec] | None, s: PluginSpec[Any],
              m: PluginSpec[Any]) -> dict[Any, Any]:
        return {} if seqs == [] else ev.cells(s, [m], seqs)

    label = (seg0.label, model0.label)
    d0, d1 = cells(None, seg0, model0), cells(None, seg, model)
    t0 = cells(test, seg0, model0)
    # the factors found replace the ones the cells ran with (the model's defaults)
    scale, by_ttc = ev.calibration(d1, seg.label, model.label, model.params["interval_level"],
                                   IntervalScales.of_params(model.params))
    calibrated = with_params(model, {"interval_scale": scale, "interval_scale_by_ttc":
                                     list(by_ttc)}) if math.isfinite(scale) else model
    d2, t2 = cells(None, seg, calibrated), cells(test, seg, calibrated)
    pair = PairResult(*label, ev.score(d0, *label), ev.score(d1, *label), ev.score(t0, *label),
                      ev.score(t2, *label), seg_res, model_res, scale, by_ttc)
    pair.coverage_dev = (ev.coverage(d0, *label), ev.coverage(d2, *label))
    pair.coverage_test = (ev.coverage(t0, *label), ev.coverage(t2, *label))
    return pair


def _begin(out_dir: Path, config: RunConfig, seed: int) -> None:
    """The output folder; one holding a tune of another config or seed is refused."""
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError(f"--out '{out_dir}' exists and is not a directory")
    marker = out_dir / "tune.json"
    if marker.is_file():
        try:
            old = json.loads(marker.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            old = {}
        same = old.get("config") == json.loads(json.dumps(config.raw)) \
            and old.get("seed") == seed
        if not same:
            raise ConfigError(f"--out '{out_dir}' holds a tune of another config or seed; "
                              "choose another folder (a tune resumes only its own studies)")
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(marker, {"config": config.raw, "seed": seed})


def _fmt(v: float) -> str:
    return "-" if math.isnan(v) else f"{100 * v:.2f}" if abs(v) < 10 else f"{v:.3g}"


def _num(v: float) -> str:
    return "-" if math.isnan(v) else f"{v:.3g}"


def _cov(pair: tuple[float, float]) -> str:
    return " -> ".join("-" if math.isnan(v) else f"{100 * v:.0f} %" for v in pair)


def _write(out_dir: Path, config: RunConfig, result: TuneResult, trials: int, seed: int,
           command: str) -> None:
    rows = [p.row(result.metric) for p in result.pairs]
    write_csv(out_dir / "tune.csv", _COLUMNS, ([r[c] for c in _COLUMNS] for r in rows))
    write_json(out_dir / "tune.json", {"config": config.raw, "seed": seed, "trials": trials,
                                       "metric": result.metric, "command": command,
                                       "seconds": round(result.seconds, 1),
                                       "notes": result.notes})
    atomic_write_text(out_dir / "tuned.yaml", tuned_yaml(config, result, trials, seed, command))
    atomic_write_text(out_dir / "tune.md", tune_markdown(config, result, trials, seed, command))


def tuned_yaml(config: RunConfig, result: TuneResult, trials: int, seed: int,
               command: str) -> str:
    """``tuned.yaml``: the chosen parameters, by segmenter and by pair."""
    import yaml

    segs: dict[str, Any] = {}
    models: dict[str, Any] = {}
    for p in result.pairs:
        if p.seg_study.best_params:
            segs[p.segmenter] = p.seg_study.best_params
        if p.params():
            models[f"{p.segmenter}/{p.model}"] = p.params()
    head = (f"# parameters chosen on the dev split of '{config.name}' by: {command}\n"
            f"# ({trials} trials per stage, seed {seed}); use: ttcbench run CONFIG --params "
            "tuned.yaml\n")
    doc = {"format": TUNED_FORMAT, "suite": config.name, "metric": result.metric,
           "segmenters": segs, "models": models}
    return head + yaml.safe_dump(doc, sort_keys=False)


def tune_markdown(config: RunConfig, result: TuneResult, trials: int, seed: int,
                  command: str) -> str:
    """``tune.md``: default vs tuned per pair, on dev and on test."""
    metric = result.metric
    lines = [f"### Tune of `{config.name}`", "",
             f"`{command}`: {trials} trials per segmenter and per pair (seed {seed}), on the "
             f"dev split ({len(_split(config, 'dev'))} sequences); checked on the test split "
             f"({len(_split(config, 'test'))} sequences); {result.seconds:.0f} s in all.", "",
             f"`{metric}` in % (lower is better); a pair's trials: its segmenter's and its "
             "own.", "",
             "| segmenter | model | default dev | tuned dev | default test | tuned test | "
             "trials | pruned | s | scale | coverage dev | coverage test |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in result.pairs:
        lines.append(f"| {p.segmenter} | {p.model} | {_fmt(p.default_dev)} | "
                     f"{_fmt(p.tuned_dev)} | {_fmt(p.default_test)} | {_fmt(p.tuned_test)} | "
                     f"{p.seg_study.trials}+{p.model_study.trials} | "
                     f"{p.seg_study.pruned + p.model_study.pruned} | "
                     f"{p.seg_study.seconds + p.model_study.seconds:.0f} | "
                     f"{_num(p.interval_scale)} | {_cov(p.coverage_dev)} | "
                     f"{_cov(p.coverage_test)} |")
    lines += ["", "scale: the split-conformal `interval_scale` on dev (the spread of the TTC "
              "interval in 1/TTC); coverage: the share of approaching frames whose 90 % TTC "
              "interval holds the truth, default -> tuned and calibrated.", "",
              *(f"- {n}" for n in result.notes)]
    return "\n".join(lines).rstrip() + "\n"
