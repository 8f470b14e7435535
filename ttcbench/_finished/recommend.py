"""One recommendation over several suites: the pair whose rank holds up everywhere.

A pair (segmenter x model) that wins one suite may fail another (rendered scenes against a
real drive). ``ttcbench recommend RUN ...`` reads each finished run's board (``metrics.json``,
:func:`~ttcbench._score.board.read_board`) and ``run.json``, keeps the pairs every run has
(by label, ``ok`` in all), ranks them within each
run by that run's own ranking metric (``ranked_by``: the order of its leaderboard), and orders
them by the **mean of those ranks**, ties broken by the worst rank. The first row is the
recommendation for footage of unknown kind; the table shows each run's rank and metric so that
a reader sees where a pair is weak.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ttcbench._record import read_record
from ttcbench._report.display import format_value
from ttcbench._score.board import read_board
from ttcbench.errors import DataError

__all__ = ["Standing", "SuiteBoard", "recommend", "recommendation_markdown", "suite_board"]


@dataclass(frozen=True)
class SuiteBoard:
    """One run's ranking: its name, ranking metric and each pair's metric value in order."""

    name: str
    ranked_by: str
    order: list[tuple[str, str]]
    value: dict[tuple[str, str], float]
    #: the split the board is scored on: "test", or "dev" for a run with no test data
    split: str = "test"
    #: the pairs no significant difference separates from the first (rank range from 1)
    first: frozenset[tuple[str, str]] = frozenset()
    #: each pair's cost, microseconds per frame
    cost: dict[tuple[str, str], float] = field(default_factory=dict)


@dataclass(frozen=True)
class Standing:
    """A pair's ranks (among the common pairs) and metric values in every suite."""

    segmenter: str
    model: str
    ranks: tuple[int, ...]
    values: tuple[float, ...]

    @property
    def mean_rank(self) -> float:
        """The mean of the per-suite ranks."""
        return sum(self.ranks) / len(self.ranks)


def suite_board(run: Path) -> SuiteBoard:
    """A finished run's ranking (its board from ``metrics.json``, its name from ``run.json``)."""
    if not (run / "run.json").is_file():
        raise DataError(f"{run}: not a finished run (no run.json)")
    record = read_record(run / "run.json")
    board = read_board(run)
    if not board.ranked:
        raise DataError(f"{run}: nothing is ranked there (no frame has a true TTC: no ground "
                        "truth), so it cannot weigh in a recommendation; leave it out")
    by = board.ranked_by
    ok = [r for r in board if r.status == "ok"]
    pairs = [(r.segmenter, r.model) for r in ok]
    split = "test" if any(q.split == "test" for q in record.sequences) or not \
        record.sequences else "dev"
    first = frozenset((r.segmenter, r.model) for r in ok if r.rank_range.split("-")[0] == "1")
    return SuiteBoard(record.name or run.name, by, pairs,
                      {(r.segmenter, r.model): r.value(by) for r in ok}, split, first,
                      {(r.segmenter, r.model): r.value("us_per_frame") for r in ok})


def recommend(boards: Sequence[SuiteBoard]) -> list[Standing]:
    """The pairs every board ranks, best mean rank first (see the module docstring)."""
    if not boards:
        return []
    common = set(boards[0].order).intersection(*(set(b.order) for b in boards[1:]))
    out = []
    for pair in common:
        ranks = tuple(1 + [p for p in b.order if p in common].index(pair) for b in boards)
        out.append(Standing(pair[0], pair[1], ranks, tuple(b.value[pair] for b in boards)))
    return sorted(out, key=lambda s: (s.mean_rank, max(s.ranks), s.segmenter, s.model))




def recommendation_markdown(boards: Sequence[SuiteBoard], rows: Sequence[Standing]) -> str:
    """The table: mean rank, then each suite's rank and ranking metric."""
    head = ["rank", "segmenter", "model", "mean rank",
            *(f"{b.name}{'' if b.split == 'test' else ' (dev only)'}: rank ({b.ranked_by})"
              for b in boards)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, s in enumerate(rows, 1):
        cells = [str(i), s.segmenter, s.model, f"{s.mean_rank:.2f}",
                 *(f"{r} ({format_value(b.ranked_by, v)})"
                   for r, v, b in zip(s.ranks, s.values, boards, strict=True))]
        lines.append("| " + " | ".join(cells) + " |")
    n = len(rows)
    note = (f"\n{n} pairs that every run ranks; each run's rank is among them, by its own "
            "ranking metric on its test split (a run marked 'dev only' has no test data: its "
            "defaults were chosen looking at it); ordered by the mean rank (ties: the worst "
            "rank).\n")
    return "\n".join(lines) + "\n" + note + _tie_breaker(boards, rows)


def _tie_breaker(boards: Sequence[SuiteBoard], rows: Sequence[Standing]) -> str:
    """The cheapest of the pairs that share rank 1 on every board, when several do."""
    shared = [s for s in rows if all((s.segmenter, s.model) in b.first for b in boards)]
    if len(shared) < 2:
        return ""

    def cost(s: Standing) -> float:
        values = [b.cost.get((s.segmenter, s.model), math.nan) for b in boards]
        finite = [v for v in values if math.isfinite(v)]
        return sum(finite) / len(finite) if finite else math.inf

    best = min(shared, key=cost)
    return (f"\nTie-breaker: {len(shared)} pairs share rank 1 on every board (no significant "
            f"difference separates them); the cheapest is {best.segmenter} / {best.model} "
            f"({format_value('us_per_frame', cost(best))} a frame).\n")
