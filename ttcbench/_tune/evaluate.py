"""Scoring a segmenter and models on a split of a config: what a trial's objective reads.

A trial runs the split's sequences through the ordinary job machinery (the same segmentation,
models, measurement cache and process isolation as ``ttcbench run``) and reads the ranking
metric of each pair from the cells, computed as the board computes it (frames pooled over the
split's sequences).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ttcbench._api.interfaces import Segmenter, SizeModel
from ttcbench._cell import Cell, CellKey
from ttcbench._run.executors import execute
from ttcbench._run.jobs import SequenceJob
from ttcbench._run.resolve import PluginSpec, RunConfig, SequenceSpec
from ttcbench._run.tuned import with_params
from ttcbench._score.metrics import MetricsOptions, aggregate

__all__ = ["Evaluator", "with_params"]


@dataclass
class Evaluator:
    """Runs plugins on ``sequences`` and scores them by ``metric``.

    ``cache_dir`` keeps the measurement series, keyed by the segmenter's parameters: the
    trials of a model reuse one segmentation.
    """

    sequences: Sequence[SequenceSpec]
    config: RunConfig
    metric: str
    cache_dir: Path
    workers: int = 0

    @property
    def options(self) -> MetricsOptions:
        """The config's scoring options."""
        return self.config.metrics

    def cells(self, segmenter: PluginSpec[Segmenter], models: Sequence[PluginSpec[SizeModel]],
              sequences: Sequence[SequenceSpec] | None = None) -> dict[CellKey, Cell]:
        """The cells of ``segmenter`` x ``models`` on ``sequences`` (default: all)."""
        seqs = self.sequences if sequences is None else sequences
        jobs = [SequenceJob(s.name, s.meta, s.source, s.target, (segmenter,), tuple(models),
                            self.options.horizon_frames, self.cache_dir)
                for s in seqs]
        cells: dict[CellKey, Cell] = {}
        for res in execute(jobs, self.workers):
            cells.update(res.cells)
        return cells

    def score(self, cells: dict[CellKey, Cell], segmenter: str, model: str) -> float:
        """The metric of ``segmenter`` x ``model`` over ``cells`` (nan: no frames or failed)."""
        mine = [c for k, c in cells.items() if (k.segmenter, k.model) == (segmenter, model)]
        if not mine:
            return math.nan
        return float(aggregate(mine, self.options)[self.metric])
