"""``ttcbench calibrate RUN...``: interval scales from the dev cells of finished runs.

The split-conformal factor of :mod:`ttcbench.calibration`, computed on the **dev** sequences
of one or more runs (the test sequences are never read): per segmenter x model pair, and per
model over every segmenter and run (what a model's default can be, for footage whose
segmenter is not known), each as ``interval_scale`` and its factors by forecast time
(``interval_scale_by_ttc``). The scores are stated in the model's own, unscaled spread, so
the factors replace the ones the cells ran with.

A model's default is calibrated on its **sound** cells: those whose segmenter measured the
obstacle's expansion (:mod:`ttcbench._score.expansion`: the median error of the measured
expansion over half a second at most :data:`SOUND_EXPANSION_ERR`, on at least
:data:`SOUND_MEASURED` of the approaching frames). An interval states what the model is unsure
of given measurements of the obstacle; where the segmenter measured something else (lost the
obstacle, followed a distractor, a relative segmenter on a textureless scene) no interval of
the model can be right, and calibrating on those frames would widen every pair's intervals to
cover one segmenter's failure (the segmenters' table reports that failure).
The output file has the form of ``tuned.yaml``: ``ttcbench run CONFIG --params FILE`` applies
the pairs' scales.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ttcbench._cell import INTERVAL_LEVEL, TTC_HI, TTC_LO, TTC_PRED, TTC_TRUE, Cell
from ttcbench._finished.load import load_run
from ttcbench._score.coverage import interval_scores
from ttcbench._score.expansion import expansion_errors, measured_share
from ttcbench.calibration import (
    FORECAST_BINS_S,
    N_BINS,
    IntervalScales,
    binned_scores,
    mondrian_of,
)
from ttcbench.errors import DataError

__all__ = ["SOUND_EXPANSION_ERR", "SOUND_MEASURED", "Calibration", "calibrate",
           "calibration_markdown", "calibration_yaml", "sound"]

#: a cell is sound when its segmenter's expansion error (median) is at most this: a TTC
#: from the measurements alone within 25 % (beyond it the pair's error is the segmenter's)
SOUND_EXPANSION_ERR = 0.25
#: ... and it measured at least this share of the approaching frames
SOUND_MEASURED = 0.8


@dataclass(frozen=True)
class Calibration:
    """A scale, the frames it came from, and the coverage before it (of one pair or model).

    ``typical``: for a model, the median of its pairs' scales; ``sound_frames`` and
    ``sound_scale``: the frames of its sound cells (:func:`sound`) and their scale, what a
    model's default is read from; ``by_ttc``, ``sound_by_ttc``: the factors relative to the
    scale by forecast time (:func:`ttcbench.calibration.mondrian_scales`).
    """

    label: str
    frames: int
    coverage: float
    scale: float
    typical: float = math.nan
    sound_frames: int = 0
    sound_scale: float = math.nan
    by_ttc: tuple[float, ...] = (1.0,) * N_BINS
    sound_by_ttc: tuple[float, ...] = (1.0,) * N_BINS


def sound(cell: Cell) -> bool:
    """Whether ``cell``'s segmenter measured the obstacle's expansion (see the module)."""
    errors = expansion_errors(cell)
    return bool(errors.size and float(np.median(errors)) <= SOUND_EXPANSION_ERR
                and measured_share(cell) >= SOUND_MEASURED)


def calibrate(runs: Sequence[Path], level: float = 0.9
              ) -> tuple[list[Calibration], list[Calibration]]:
    """The scales of every pair and of every model, from the runs' dev cells."""
    pairs: dict[str, list[tuple[Cell, IntervalScales]]] = {}
    models: dict[str, list[tuple[Cell, IntervalScales]]] = {}
    for run in runs:
        loaded = load_run(run)
        ran = {m.label: IntervalScales.of_params(m.params) for m in loaded.record.models}
        dev = [c for c in loaded.cells.values() if c.meta.split == "dev"]
        for c in dev:
            entry = (c, ran.get(c.key.model, IntervalScales()))
            pairs.setdefault(f"{c.key.segmenter}/{c.key.model}", []).append(entry)
            models.setdefault(c.key.model, []).append(entry)
    if not pairs:
        raise DataError("no dev sequences in " + ", ".join(map(str, runs)) + ": calibration "
                        "reads the dev split only (mark sequences 'split: dev')")
    by_pair = [_one(k, v, level) for k, v in pairs.items()]
    by_model = []
    for model, cells in models.items():
        one = _one(model, cells, level)
        mine = [p.scale for p in by_pair
                if p.label.split("/", 1)[1] == model and math.isfinite(p.scale)]
        good = _one(model, [(c, ran) for c, ran in cells if sound(c)], level)
        by_model.append(replace(one, typical=float(np.median(mine)) if mine else math.nan,
                                sound_frames=good.frames, sound_scale=good.scale,
                                sound_by_ttc=good.by_ttc))
    return by_pair, by_model


def _one(label: str, cells: list[tuple[Cell, IntervalScales]], level: float) -> Calibration:
    parts = [binned_scores(c[TTC_TRUE], c[TTC_PRED], c[TTC_LO], c[TTC_HI], c[INTERVAL_LEVEL],
                           c.meta.fps, ran) for c, ran in cells]
    covered = [interval_scores(c).covered for c, _ in cells]
    cov = np.concatenate(covered) if covered else np.empty(0)
    pooled, rel = mondrian_of(parts, level)
    return Calibration(label, sum(len(s) for s, _ in parts),
                       float(cov.mean()) if cov.size else math.nan, pooled, by_ttc=rel)


def calibration_yaml(pairs: Sequence[Calibration], runs: Sequence[Path], command: str) -> str:
    """The pairs' scales in the form of ``tuned.yaml`` (for ``--params``)."""
    import yaml

    doc = {"format": 1, "suite": ",".join(p.name for p in runs), "metric": "interval_coverage",
           "segmenters": {},
           "models": {p.label: {"interval_scale": round(p.scale, 4),
                                "interval_scale_by_ttc": [round(v, 4) for v in p.by_ttc]}
                      for p in pairs if math.isfinite(p.scale)}}
    return (f"# interval scales calibrated on the dev cells of {len(runs)} run(s) by: "
            f"{command}\n" + yaml.safe_dump(doc, sort_keys=False))


def calibration_markdown(pairs: Sequence[Calibration], models: Sequence[Calibration]) -> str:
    """The scales per model (pooled) and per pair, with the coverage the cells had."""
    def num(v: float) -> str:
        return "-" if math.isnan(v) else f"{v:.3g}"

    def bins(v: tuple[float, ...]) -> str:
        return " / ".join(f"{x:.2f}" for x in v)

    def rows(items: Sequence[Calibration], typical: bool) -> list[str]:
        return [f"| {c.label} | {c.frames} | "
                f"{'-' if math.isnan(c.coverage) else f'{100 * c.coverage:.0f} %'} | "
                f"{num(c.scale)} |" + (f" {num(c.typical)} | {c.sound_frames} | "
                                       f"{num(c.sound_scale)} | {bins(c.sound_by_ttc)} |"
                                       if typical else f" {bins(c.by_ttc)} |")
                for c in items]

    edges = ", ".join(f"{e:g}" for e in FORECAST_BINS_S)
    return "\n".join([
        "| model | dev frames | coverage as run | interval_scale, all frames | median of its "
        "pairs | frames of sound cells | interval_scale, sound cells | by forecast time, "
        "sound cells |", "|---|---|---|---|---|---|---|---|", *rows(models, True), "",
        "| pair | dev frames | coverage as run | interval_scale | by forecast time |",
        "|---|---|---|---|---|", *rows(pairs, False), "",
        f"by forecast time: `interval_scale_by_ttc`, the factors on `interval_scale` for frames "
        f"whose TTC forecast is below {edges} s and beyond (split-conformal per bin)"]) + "\n"
