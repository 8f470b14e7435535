"""Scoring a segmenter and models on a split of a config: what a trial's objective reads.

A trial runs the split's sequences through the ordinary job machinery (the same segmentation,
models, measurement cache and process isolation as ``ttcbench run``) and reads the ranking
metric of each pair from the cells, computed as the board computes it (frames pooled over the
split's sequences).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import cast

from ttcbench._api.interfaces import Segmenter, SizeModel, Source
from ttcbench._cell import INTERVAL_LEVEL, TTC_HI, TTC_LO, TTC_PRED, TTC_TRUE, Cell, CellKey
from ttcbench._run.jobs import SequenceJob, run_job
from ttcbench._run.pool import WorkerPool
from ttcbench._run.resolve import PluginSpec, RunConfig, SequenceSpec
from ttcbench._run.store import code_digest
from ttcbench._run.tuned import with_params
from ttcbench._score.metrics import MetricsOptions, aggregate
from ttcbench._tune.frames import StoredFrames
from ttcbench.calibration import IntervalScales, binned_scores, mondrian_of

__all__ = ["Evaluator", "with_params"]


@dataclass
class Evaluator:
    """Runs plugins on ``sequences`` and scores them by ``metric``.

    ``cache_dir`` keeps the measurement series, keyed by the segmenter's parameters: the
    trials of a model reuse one segmentation. ``pool`` runs the sequences of a trial in its
    worker processes (kept for the whole tune: starting interpreters per trial would cost
    more than most trials); without one they run in this process.
    """

    sequences: Sequence[SequenceSpec]
    config: RunConfig
    metric: str
    cache_dir: Path
    pool: WorkerPool | None = None

    @property
    def options(self) -> MetricsOptions:
        """The config's scoring options."""
        return self.config.metrics

    def cells(self, segmenter: PluginSpec[Segmenter], models: Sequence[PluginSpec[SizeModel]],
              sequences: Sequence[SequenceSpec] | None = None) -> dict[CellKey, Cell]:
        """The cells of ``segmenter`` x ``models`` on ``sequences`` (default: all)."""
        seqs = self.sequences if sequences is None else sequences
        jobs = [SequenceJob(s.name, s.meta, self._stored(s), s.target, (segmenter,),
                            tuple(models), self.options.horizon_frames, self.cache_dir)
                for s in seqs]
        cells: dict[CellKey, Cell] = {}
        results = self.pool.run(jobs) if self.pool is not None else [run_job(j) for j in jobs]
        for res in results:
            cells.update(res.cells)
        return cells

    def _stored(self, seq: SequenceSpec) -> Source:
        """The sequence's source, its frames kept for the tune (:class:`StoredFrames`)."""
        # keyed by what the frames are made of: the source's fingerprint and code
        key = hashlib.sha256(json.dumps(
            [seq.source.fingerprint(), code_digest(type(seq.source).__module__)],
            sort_keys=True, default=str).encode()).hexdigest()[:16]
        path = self.cache_dir / "frames" / f"{seq.name}-{key}.npy"
        return cast(Source, StoredFrames(seq.source, path))

    def coverage(self, cells: dict[CellKey, Cell], segmenter: str, model: str) -> float:
        """The share of the pair's approaching frames whose TTC interval holds the truth."""
        mine = [c for k, c in cells.items() if (k.segmenter, k.model) == (segmenter, model)]
        return float(aggregate(mine, self.options)["interval_coverage"]) if mine else math.nan

    def calibration(self, cells: dict[CellKey, Cell], segmenter: str, model: str,
                    level: float, ran: IntervalScales) -> tuple[float, tuple[float, ...]]:
        """The pair's split-conformal calibration from ``cells``, run with ``ran``.

        ``interval_scale`` and ``interval_scale_by_ttc`` (:func:`mondrian_scales`; a nan scale:
        too few frames).
        """
        return mondrian_of((binned_scores(c[TTC_TRUE], c[TTC_PRED], c[TTC_LO], c[TTC_HI],
                                          c[INTERVAL_LEVEL], c.meta.fps, ran)
                            for k, c in cells.items()
                            if (k.segmenter, k.model) == (segmenter, model)), level)

    def score(self, cells: dict[CellKey, Cell], segmenter: str, model: str) -> float:
        """The metric of ``segmenter`` x ``model`` over ``cells`` (nan: no frames or failed)."""
        mine = [c for k, c in cells.items() if (k.segmenter, k.model) == (segmenter, model)]
        if not mine:
            return math.nan
        return float(aggregate(mine, self.options)[self.metric])
