r"""Dev and test splits: the board ranks by ``test``; ``dev`` is shown beside it, with the gap.

A sequence is ``dev`` (what estimators and their defaults may be tuned on) or ``test`` (what
the board ranks by). When a run has both, every leaderboard metric is computed on the test
cells; the ranking metric is also computed on the dev cells (``dev_<metric>``) and the
**generalisation gap** is test - dev in the metric's unit (``gap``), with a bootstrap
interval (``gap_ci_lo``, ``gap_ci_hi``) that resamples the test scenarios and the dev
scenarios independently (they are different scenes: no pairing). A row is flagged
(``gap_flag`` = 1) when its whole interval lies more than :data:`GAP_MARGIN` (a quarter) of
the dev score on the worse side: its test score is much worse than its dev score, by more
than resampling explains, the sign of an estimator fitted to its dev data (a few percent
worse on other scenes is what any estimator shows). Without two scenarios on each side
there is no interval and no flag.

A run with only dev sequences (a suite whose only real footage is what defaults were chosen
on) is scored on them and says so; a run with only test sequences (footage of one's own: the
default split) is scored as it is.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ttcbench._cell import Cell, Cells
from ttcbench._score.bootstrap import replicate_draws, replicates
from ttcbench._score.frames import stat
from ttcbench._score.metrics import MetricsOptions, aggregate, metric
from ttcbench._score.policies import Warnings

__all__ = ["DEV", "GAP_COLUMNS", "GAP_MARGIN", "TEST", "Split", "add_gap", "split_cells"]

DEV, TEST = "dev", "test"
#: the columns a board of a run with both splits adds (``dev_<metric>`` is the first)
GAP_COLUMNS = ("gap", "gap_ci_lo", "gap_ci_hi", "gap_flag")
#: a flagged gap is worse than this share of the dev score over its whole interval
GAP_MARGIN = 0.25


@dataclass(frozen=True)
class Split:
    """The cells a board scores, the dev cells shown beside them, and the note to print."""

    scored: Cells
    dev: Cells
    name: str  # the split of the scored cells: "test", or "dev" when the run has no test
    note: str | None = None


def split_cells(cells: Cells) -> Split:
    """Which cells the board ranks by (test, if any) and which are dev beside them."""
    test = {k: c for k, c in cells.items() if c.meta.split == TEST}
    dev = {k: c for k, c in cells.items() if c.meta.split == DEV}
    if test and dev:
        return Split(test, dev, TEST)
    if dev:
        return Split(dev, {}, DEV, "no test data in this suite: every sequence is dev (what "
                     "defaults may be chosen on), so the board does not show how the "
                     "estimators generalise")
    return Split(cells, {}, TEST)


def _of(cells: Cells, seg: str, model: str) -> list[Cell]:
    return [c for k, c in cells.items() if (k.segmenter, k.model) == (seg, model)]


def add_gap(rows: list[dict[str, Any]], split: Split, by: str, options: MetricsOptions,
            warn: Warnings | None) -> None:
    """Add ``dev_<by>`` and the gap columns to ``rows`` (in place) when both splits ran."""
    if not split.dev:
        return
    dev_groups = _groups(split.dev)
    test_groups = _groups(split.scored)
    sign = -1.0 if metric(by).higher_is_better else 1.0
    boot = (options.bootstrap_resamples > 0 and len(dev_groups) >= 2
            and len(test_groups) >= 2)
    for row in rows:
        seg, model = row["segmenter"], row["model"]
        dev_cells, test_cells = _of(split.dev, seg, model), _of(split.scored, seg, model)
        dev_value = float(aggregate(dev_cells, options, _warn(dev_cells, warn))[by]) \
            if dev_cells else math.nan
        row[f"dev_{by}"] = dev_value
        row["gap"] = float(row.get(by, math.nan)) - dev_value
        row["gap_ci_lo"] = row["gap_ci_hi"] = math.nan
        row["gap_flag"] = 0
        if not (boot and dev_cells and test_cells):
            continue
        n = options.bootstrap_resamples
        t = replicates(test_cells, test_groups, replicate_draws(
            len(test_groups), n, options.bootstrap_seed), [by], options, warn)[by]
        d = replicates(dev_cells, dev_groups, replicate_draws(
            len(dev_groups), n, options.bootstrap_seed + 1), [by], options, warn)[by]
        gap = t - d
        q = 100.0 * (1.0 - options.ci_level) / 2.0
        lo, hi = stat(gap, q), stat(gap, 100.0 - q)
        row["gap_ci_lo"], row["gap_ci_hi"] = lo, hi
        worse_lo = lo if sign > 0 else -hi  # the gap's interval, worse side positive
        margin = GAP_MARGIN * abs(dev_value) if math.isfinite(dev_value) else math.inf
        row["gap_flag"] = int(math.isfinite(worse_lo) and worse_lo > margin)


def _groups(cells: Cells) -> list[str]:
    return list(dict.fromkeys(c.meta.scenario for c in cells.values()))


def _warn(cells: Sequence[Cell], warn: Warnings | None) -> list[np.ndarray] | None:
    return None if warn is None else [warn[c.key] for c in cells]

