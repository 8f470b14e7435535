r"""Confidence intervals of leaderboard metrics and ranks that tie where nothing separates them.

**Resampling unit.** A row's metrics pool the frames of its sequences, and the frames of one
sequence (and the seeds of one scenario: the same scene, other noise) are not independent, so
the bootstrap resamples *scenarios*: each replicate draws as many scenarios as the suite has,
with replacement, and recomputes the metric on the cells of the drawn scenarios (a scenario
drawn twice counts twice). Every row uses the same draws, so two rows are compared on the same
replicate suites (a paired bootstrap). The seed is fixed (``metrics.bootstrap_seed``): tables
are reproducible. With fewer than two scenarios there is nothing to resample and the intervals
are blank; with a handful, the intervals are coarse (there are only so many distinct draws).

**Intervals.** The percentile interval of the replicates at ``metrics.ci_level`` (95 %):
``<metric>_ci_lo`` and ``<metric>_ci_hi`` for the ranking metric and the metrics shown with
``intervals`` (:func:`~ttcbench._score.metrics.shown_in`).

**Ranks.** Row j is *significantly better* than row i when it is better in at least
``ci_level`` of the replicates (one-sided). A row's rank range runs from 1 + the number of rows
significantly better than it to the number of rows not significantly worse than it; it is
shown as ``2-5`` when it spans several places. ``p_worse_than_best`` is the share of replicates
in which the row is worse than the first-ranked one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import Cell
from ttcbench._score.frames import stat
from ttcbench._score.metrics import MetricsOptions, metric, shown_in
from ttcbench._score.policies import Warnings
from ttcbench._score.scores import Scores

__all__ = ["add_confidence", "rank_ranges", "replicate_draws", "replicates"]

FloatArray = NDArray[np.float64]



def replicate_draws(n_groups: int, resamples: int, seed: int) -> NDArray[np.int64]:
    """(resamples, n_groups) indices of the groups each replicate draws, with replacement."""
    rng = np.random.default_rng(seed)
    return rng.integers(0, n_groups, size=(resamples, n_groups))


def replicates(cells: Sequence[Cell], groups: Sequence[str], draws: NDArray[np.int64],
               names: Sequence[str], options: MetricsOptions,
               warn: Warnings | None) -> dict[str, FloatArray]:
    """Each metric of ``names`` on the cells of every drawn set of groups (nan: none drawn).

    A draw is a multiset of groups, so draws that differ only in order score alike: each
    distinct multiset is scored once (with two scenarios there are three of them).
    """
    by_group: dict[str, list[Cell]] = {g: [] for g in groups}
    for c in cells:
        by_group.setdefault(c.meta.scenario, []).append(c)
    members = [by_group[g] for g in groups]
    cache: dict[tuple[str, int], Any] = {}
    unique, inverse = np.unique(np.sort(draws, axis=1), axis=0, return_inverse=True)
    values = {name: np.full(len(unique), np.nan) for name in names}
    for u, draw in enumerate(unique):
        chosen = [c for i in draw for c in members[i]]
        if not chosen:
            continue
        scores = Scores(chosen, options, None if warn is None else [warn[c.key] for c in chosen],
                        cache)
        for name in names:
            values[name][u] = metric(name).compute(scores)
    index = np.asarray(inverse).reshape(-1)
    return {name: v[index] for name, v in values.items()}


def _better(a: FloatArray, b: FloatArray, sign: float) -> float:
    """Share of replicates in which ``a`` is better than ``b`` (nan pairs left out)."""
    ok = ~(np.isnan(a) | np.isnan(b))
    if not ok.any():
        return math.nan
    return float(np.mean(sign * (a[ok] - b[ok]) < 0))


def rank_ranges(reps: Sequence[FloatArray], sign: float, level: float) -> list[tuple[int, int]]:
    """The (best, worst) place of each row given its replicates, in row order."""
    n = len(reps)
    better = np.array([[_better(reps[j], reps[i], sign) if i != j else 0.0 for j in range(n)]
                       for i in range(n)])  # better[i, j]: j better than i
    better = np.nan_to_num(better, nan=0.0)
    out = []
    for i in range(n):
        above = int(np.sum(better[i] >= level))
        below = int(np.sum(better[:, i] >= level))  # rows i is significantly better than
        out.append((1 + above, n - below))
    return out


def add_confidence(rows: list[dict[str, Any]], cells_of: Mapping[tuple[str, str], list[Cell]],
                   by: str, options: MetricsOptions, warn: Warnings | None) -> str | None:
    """Add intervals, ``p_worse_than_best`` and ``rank_range`` to ranked ``rows`` (in place).

    ``rows`` are the ranked rows with status ok, best first; ``cells_of`` maps (segmenter,
    model) to the row's cells. Returns a note when no interval could be computed.
    """
    groups = list(dict.fromkeys(c.meta.scenario for cs in cells_of.values() for c in cs))
    names = list(dict.fromkeys((by, *shown_in("intervals"))))
    for row in rows:
        row["rank_range"] = str(int(row["rank"]))
    if options.bootstrap_resamples == 0 or not rows:
        return None
    if len(groups) < 2:
        return (f"one scenario ({groups[0] if groups else 'none'}): no confidence intervals "
                "(the bootstrap resamples scenarios)")
    draws = replicate_draws(len(groups), options.bootstrap_resamples, options.bootstrap_seed)
    reps = [replicates(cells_of[(r["segmenter"], r["model"])], groups, draws, names, options,
                        warn) for r in rows]
    q = (1.0 - options.ci_level) / 2.0
    for row, rep in zip(rows, reps, strict=True):
        for name in names:
            row[f"{name}_ci_lo"] = stat(rep[name], 100.0 * q)
            row[f"{name}_ci_hi"] = stat(rep[name], 100.0 * (1.0 - q))
    sign = -1.0 if metric(by).higher_is_better else 1.0
    best = reps[0][by]
    for row, rep in zip(rows, reps, strict=True):
        row["p_worse_than_best"] = _better(best, rep[by], sign) if row is not rows[0] else 0.0
    for row, (lo, hi) in zip(rows, rank_ranges([r[by] for r in reps], sign, options.ci_level),
                             strict=True):
        lo, hi = min(lo, int(row["rank"])), max(hi, int(row["rank"]))
        row["rank_range"] = str(lo) if lo == hi else f"{lo}-{hi}"
    return None
