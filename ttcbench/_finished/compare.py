"""``ttcbench compare RUN_A RUN_B``: what changed, cell by cell, and whether it is significant.

For every segmenter x model both runs have, on the sequences both have (they must be the same
sequences by content: :mod:`ttcbench._finished.comparable`), each metric of
metric shown with intervals (and the ranking metric) is computed for both runs
on the same bootstrap draws of the scenarios (a paired bootstrap, fixed seed). A change is
*improved* or *regressed* when B is better, or worse, than A in at least ``ci_level`` of the
draws; otherwise it is within the noise. Warning metrics follow each run's first policy.

A pair that B runs but that failed on some of the shared sequences it has in A (a crash, a
time-out) has **regressed on every metric**, whatever its numbers on the rest: a plugin that
crashes must not pass a CI gate by being compared only where it survived.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ttcbench._cell import Cell
from ttcbench._finished.comparable import failed_sequences, sequence_fingerprints
from ttcbench._finished.load import LoadedRun, load_run, recorded_policies
from ttcbench._report.display import format_value
from ttcbench._score.bootstrap import replicate_draws, replicates
from ttcbench._score.metrics import metric, shown_in
from ttcbench._score.policies import Warnings, first_warnings, policy_warnings
from ttcbench._score.scores import Scores
from ttcbench.errors import DataError

__all__ = ["Change", "compare_runs", "format_changes", "parse_pair"]


@dataclass(frozen=True)
class Change:
    """One metric of one segmenter x model, in run A and run B."""

    segmenter: str
    model: str
    metric: str
    a: float
    b: float
    p_worse: float
    p_better: float
    verdict: str  # "improved", "regressed" or "same"
    #: shared sequences the pair has in A but not in B (its cells failed there)
    lost: int = 0
    #: B's pair when ``--pair`` compares different labels (else the same as A's)
    b_pair: tuple[str, str] | None = None

    @property
    def label(self) -> str:
        """``segmenter / model``, or ``A pair -> B pair`` for a ``--pair``."""
        a = f"{self.segmenter} / {self.model}"
        if self.b_pair is None or self.b_pair == (self.segmenter, self.model):
            return a
        return f"{a} -> {self.b_pair[0]} / {self.b_pair[1]}"


Pair = tuple[str, str]


def parse_pair(text: str, a: LoadedRun, b: LoadedRun) -> list[tuple[Pair, Pair]]:
    """The pairs ``A=B`` of ``--pair`` names.

    Each side is ``segmenter/model``, or a model label alone (then every segmenter both runs
    have).
    """
    left, sep, right = text.partition("=")
    if not sep or not left or not right:
        raise DataError(f"--pair '{text}': expected A_LABEL=B_LABEL, each 'segmenter/model' "
                        "or a model label")
    if ("/" in left) != ("/" in right):
        raise DataError(f"--pair '{text}': give both sides as 'segmenter/model' or both as "
                        "a model label")
    if "/" in left:
        sides = [tuple(side.split("/", 1)) for side in (left, right)]
        out = [(sides[0], sides[1])]
    else:
        out = [((s, left), (s, right)) for s in a.segmenters if s in b.segmenters]
    for pa, pb in out:
        for run, (seg, model), which in ((a, pa, "A"), (b, pb, "B")):
            if seg not in run.segmenters or model not in run.models:
                raise DataError(f"--pair '{text}': run {which} has no segmenter x model "
                                f"'{seg}/{model}' (segmenters: {', '.join(run.segmenters)}; "
                                f"models: {', '.join(run.models)})")
    return [(tuple(pa), tuple(pb)) for pa, pb in out]  # type: ignore[misc]


def _warn(run: LoadedRun) -> Warnings | None:
    policies = recorded_policies(run.record)
    warn, _ = policy_warnings(run.cells, policies[:1])
    return first_warnings(warn, [p for p, _ in policies[:1]])


def compare_runs(path_a: Path, path_b: Path, pairs: Sequence[str] = ()) -> list[Change]:
    """Every metric change from run A to run B (see the module docstring).

    ``pairs`` (``--pair A=B``) compares the named labels instead of the same labels: "is my
    model better than inverse-kalman?" (A and B may be the same run).
    """
    a, b = load_run(path_a), load_run(path_b)
    fa, fb = sequence_fingerprints(a), sequence_fingerprints(b)
    # a sequence B was configured with but lost entirely (its source failed) is compared:
    # every pair of B lost it
    shared = sorted(set(fa) & (set(fb) | failed_sequences(b)))
    if not shared:
        raise DataError(f"'{path_a}' and '{path_b}' share no sequence")
    for name in shared:
        if name in fb and fa[name] != fb[name]:
            raise DataError(f"sequence '{name}' differs between '{path_a}' and '{path_b}' "
                            "(source, parameters or ground truth): not comparable")
    matched: list[tuple[Pair, Pair]] = (
        [p for text in pairs for p in parse_pair(text, a, b)] if pairs else
        [((s, m), (s, m)) for s in a.segmenters for m in a.models
         if s in b.segmenters and m in b.models])
    if not matched:
        raise DataError(f"'{path_a}' and '{path_b}' share no segmenter x model")
    options = a.options
    names = list(dict.fromkeys((options.rank_by, *shown_in("intervals"))))
    groups = list(dict.fromkeys(c.meta.scenario for k, c in a.cells.items()
                                if k.sequence in shared))
    draws = replicate_draws(len(groups), max(options.bootstrap_resamples, 1),
                            options.bootstrap_seed)
    warn_a, warn_b = _warn(a), _warn(b)
    out = []
    for (seg, model), pb in matched:
        ca = _cells(a, seg, model, shared)
        cb = _cells(b, *pb, shared)
        if not ca:
            continue
        lost = len({c.key.sequence for c in ca} - {c.key.sequence for c in cb})
        if lost:
            sa = Scores(ca, options, None if warn_a is None else [warn_a[c.key] for c in ca])
            out += [Change(seg, model, name, metric(name).compute(sa), math.nan, 1.0, 0.0,
                           "regressed", lost, pb) for name in names]
            continue
        ra = replicates(ca, groups, draws, names, options, warn_a)
        rb = replicates(cb, groups, draws, names, options, warn_b)
        sa = Scores(ca, options, None if warn_a is None else [warn_a[c.key] for c in ca])
        sb = Scores(cb, options, None if warn_b is None else [warn_b[c.key] for c in cb])
        for name in names:
            change = _change(seg, model, name, metric(name).compute(sa),
                             metric(name).compute(sb), ra[name], rb[name], options.ci_level)
            out.append(replace(change, b_pair=pb))
    return out


def _cells(run: LoadedRun, seg: str, model: str, shared: list[str]) -> list[Cell]:
    return [c for k, c in run.cells.items()
            if k.segmenter == seg and k.model == model and k.sequence in shared]


def _change(seg: str, model: str, name: str, va: float, vb: float, ra: np.ndarray,
            rb: np.ndarray, level: float) -> Change:
    sign = -1.0 if metric(name).higher_is_better else 1.0
    ok = ~(np.isnan(ra) | np.isnan(rb))
    if not ok.any() or math.isnan(va) or math.isnan(vb):
        return Change(seg, model, name, va, vb, math.nan, math.nan, "same")
    d = sign * (rb[ok] - ra[ok])
    p_worse, p_better = float(np.mean(d > 0)), float(np.mean(d < 0))
    verdict = ("regressed" if p_worse >= level and sign * (vb - va) > 0 else
               "improved" if p_better >= level and sign * (vb - va) < 0 else "same")
    return Change(seg, model, name, va, vb, p_worse, p_better, verdict)


def _b(c: Change) -> str:
    if c.lost:
        return f"failed on {c.lost} sequence{'s' if c.lost > 1 else ''}"
    return format_value(c.metric, c.b)


def format_changes(changes: list[Change], a: Path, b: Path) -> str:
    """The improved and regressed changes as Markdown tables, and a count of the rest."""
    lines = [f"Comparing '{b}' against '{a}' (paired bootstrap over scenarios)."]
    for verdict in ("regressed", "improved"):
        mine = [c for c in changes if c.verdict == verdict]
        lines += ["", f"{verdict.capitalize()} ({len(mine)}):"]
        if mine:
            lines += ["", "| segmenter / model | metric | A | B | P(worse) |",
                      "|---|---|---|---|---|"]
            lines += [f"| {c.label} | {c.metric} | {format_value(c.metric, c.a)} | "
                      f"{_b(c)} | {c.p_worse:.3f} |" for c in mine]
    same = sum(c.verdict == "same" for c in changes)
    lines += ["", f"Within the noise: {same} of {len(changes)} metric values."]
    return "\n".join(lines) + "\n"
