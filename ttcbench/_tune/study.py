r"""The tuning protocol: every estimator the same budget, on the dev split, by one objective.

**What is tuned.** The parameters a plugin declares tunable (:func:`ttcbench.tunable`); the
others keep the config's values. A plugin that declares nothing is tuned over nothing (and the
tune says so): its default is what it is scored with.

**Two stages, the same budget for every pair.** Segmentation is the expensive part (up to
40 ms a frame) and models are cheap on a stored measurement series, so:

1. each segmenter gets ``trials`` trials over its space; a trial segments the dev sequences
   once and scores every model of the config at its default parameters; the objective is the
   median over the models of the ranking metric (a segmenter is chosen for what every model
   can make of it, not for one model's quirks);
2. each (segmenter, model) pair gets ``trials`` trials over the model's space on the series of
   its segmenter's best parameters (measured once, then read from the cache).

So every pair gets ``trials`` segmenter trials and ``trials`` model trials, whoever wrote it.

**Objective.** The config's ranking metric (``metrics.rank_by``, or the board's fallback when
it is empty on the dev split), computed on the dev cells as the board computes it. The
estimators have no fitting step (their parameters are what the tune chooses), so there is no
training fold to hold out within dev: the test split is the held-out check, reported beside
dev and never looked at by a trial.

**Search.** Optuna's TPE sampler, seeded (the study of stage item i uses ``seed + i``); the
first trial of every study is the default, so a study's best is never worse on dev than its
default (a pair's can be: its segmenter was chosen for the median model, not for it).
Trials with several dev scenarios report the metric on the first half of them, and
the median pruner stops a trial whose half is worse than the median of the earlier trials
there (a hopeless parameter set costs half a trial). Studies live in an SQLite storage
(``study.db`` in the output folder): an interrupted tune resumes where it stopped, counting the
finished and pruned trials.
"""

from __future__ import annotations

import contextlib
import math
import signal
import statistics
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ttcbench._api.interfaces import Segmenter, SizeModel
from ttcbench._api.tuning import Dimension, search_space
from ttcbench._run.resolve import PluginSpec, SequenceSpec
from ttcbench._score.metrics import metric
from ttcbench._tune.evaluate import Evaluator, with_params

__all__ = ["Stage", "StudyResult", "run_study"]

#: the objective of a trial whose metric is undefined (nothing detected, a plugin failed)
_WORST = 1e9


@dataclass
class StudyResult:
    """One study's outcome: its best parameters and value, trials, pruned trials, time."""

    name: str
    best_params: dict[str, Any]
    best_value: float
    default_value: float
    trials: int
    pruned: int
    seconds: float
    space: list[Dimension] = field(default_factory=list)


@dataclass
class Stage:
    """A study to run: its name, the plugin tuned, and how a parameter set is scored.

    ``score(params, sequences)`` gives the objective (lower is better) on ``sequences``.
    """

    name: str
    spec: PluginSpec[Any]
    score: Callable[[dict[str, Any], Sequence[SequenceSpec]], float]


def _suggest(trial: Any, dims: Sequence[Dimension]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for d in dims:
        if d.kind == "categorical":
            out[d.name] = trial.suggest_categorical(d.name, list(d.choices))
        elif d.kind == "int":
            out[d.name] = trial.suggest_int(d.name, int(d.low), int(d.high), log=d.log,
                                            step=int(d.step or 1))
        else:
            out[d.name] = trial.suggest_float(d.name, d.low, d.high, log=d.log,
                                              step=None if d.log else d.step)
    return out


def _halves(sequences: Sequence[SequenceSpec]) -> list[list[SequenceSpec]]:
    """The sequences in two halves by scenario (one part when there is one scenario)."""
    scenarios = list(dict.fromkeys(s.meta.scenario for s in sequences))
    if len(scenarios) < 2:
        return [list(sequences)]
    first = set(scenarios[: len(scenarios) // 2])
    return [[s for s in sequences if s.meta.scenario in first],
            [s for s in sequences if s.meta.scenario not in first]]


def _in_space(params: dict[str, Any], dims: Sequence[Dimension]) -> dict[str, Any]:
    """The defaults of the tuned parameters (clipped into the space, as Optuna needs)."""
    out = {}
    for d in dims:
        v = params.get(d.name)
        if d.kind == "categorical":
            if v in d.choices:
                out[d.name] = v
        elif isinstance(v, (int, float)) and math.isfinite(v):
            out[d.name] = min(max(v, d.low), d.high)
    return out


def run_study(stage: Stage, sequences: Sequence[SequenceSpec], trials: int, seed: int,
              storage: str, on_trial: Callable[[], None] | None = None) -> StudyResult:
    """Run (or resume) the study of ``stage`` to ``trials`` finished trials."""
    import optuna
    from optuna.trial import TrialState

    optuna.logging.set_verbosity(optuna.logging.ERROR)  # an interrupt is ours to report
    dims = search_space(stage.spec.cls.Params)
    t0 = time.perf_counter()
    if not dims:
        value = stage.score({}, sequences)
        return StudyResult(stage.name, {}, value, value, 0, 0, time.perf_counter() - t0)
    study = optuna.create_study(
        study_name=stage.name, storage=storage, load_if_exists=True, direction="minimize",
        sampler=optuna.samplers.TPESampler(seed=seed),
        pruner=optuna.pruners.MedianPruner(n_startup_trials=5, n_warmup_steps=0))
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study._storage.set_trial_state_values(t._trial_id, TrialState.FAIL)  # interrupted
    finished = (TrialState.COMPLETE, TrialState.PRUNED)
    if not study.get_trials(deepcopy=False):
        study.enqueue_trial(_in_space(stage.spec.params, dims))  # the default comes first
    parts = _halves(sequences)

    def objective(trial: Any) -> float:
        params = _suggest(trial, dims)
        if len(parts) > 1:
            trial.report(stage.score(params, parts[0]), step=0)
            if trial.should_prune():
                raise optuna.TrialPruned()
        return stage.score(params, sequences)

    left = trials - len(study.get_trials(deepcopy=False, states=finished))
    if left > 0:
        with _interruptible() as stop:
            def after(study: Any, _trial: Any) -> None:
                if on_trial is not None:
                    on_trial()
                if stop.is_set():
                    study.stop()  # the trial that ran is finished and stored

            study.optimize(objective, n_trials=left, callbacks=[after])
        if stop.is_set():
            raise KeyboardInterrupt
    done = study.get_trials(deepcopy=False, states=finished)
    complete = [t for t in done if t.state == TrialState.COMPLETE]
    best = min(complete, key=lambda t: (_value(t), t.number))
    default = min(complete, key=lambda t: t.number)
    return StudyResult(stage.name, dict(best.params), _value(best), _value(default),
                       len(done), len(done) - len(complete), time.perf_counter() - t0, dims)


@contextlib.contextmanager
def _interruptible() -> Iterator[threading.Event]:
    """Ctrl-C stops the study after the running trial (a second one stops it at once).

    An interrupt inside Optuna's bookkeeping can leave it half-done (an internal error of
    Optuna's); so the first Ctrl-C only asks the study to stop once the running trial is
    stored, and a second one is the ordinary KeyboardInterrupt.
    """
    stop = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def handler(_sig: int, _frame: Any) -> None:
        stop.set()
        signal.signal(signal.SIGINT, previous)

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield stop
    finally:
        signal.signal(signal.SIGINT, previous)


def _value(trial: Any) -> float:
    return float(trial.value) if trial.value is not None else _WORST


def objective_sign(name: str) -> float:
    """+1 for a metric where lower is better, -1 where higher is."""
    return -1.0 if metric(name).higher_is_better else 1.0


def segmenter_stage(ev: Evaluator, seg: PluginSpec[Segmenter],
                    models: Sequence[PluginSpec[SizeModel]]) -> Stage:
    """Stage 1 for ``seg``: the median over ``models`` (at their defaults) of the metric."""
    sign = objective_sign(ev.metric)

    def score(params: dict[str, Any], seqs: Sequence[SequenceSpec]) -> float:
        spec = with_params(seg, params)
        cells = ev.cells(spec, models, seqs)
        values = sorted(sign * v for m in models
                        if not math.isnan(v := ev.score(cells, spec.label, m.label)))
        values += [_WORST] * (len(models) - len(values))  # a model with no score: the worst
        return float(statistics.median(values)) if values else _WORST

    return Stage(f"segmenter/{seg.label}", seg, score)


def model_stage(ev: Evaluator, seg: PluginSpec[Segmenter], model: PluginSpec[SizeModel]
                ) -> Stage:
    """Stage 2 for ``seg`` x ``model``: the pair's metric over the model's space."""
    sign = objective_sign(ev.metric)

    def score(params: dict[str, Any], seqs: Sequence[SequenceSpec]) -> float:
        spec = with_params(model, params)
        value = ev.score(ev.cells(seg, [spec], seqs), seg.label, spec.label)
        return _WORST if math.isnan(value) else sign * value

    return Stage(f"model/{seg.label}/{model.label}", model, score)


def storage_url(out_dir: Path) -> str:
    """The Optuna storage of a tune in ``out_dir`` (an SQLite file)."""
    return f"sqlite:///{(out_dir / 'study.db').resolve()}"
