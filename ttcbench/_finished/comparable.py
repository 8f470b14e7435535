"""What makes two runs comparable: the same sequences (by content) and the same metric options.

A sequence's fingerprint is its source (plugin and parameters as ``run.json`` records them,
with data paths written relative to ``${TTCBENCH_DATA}``) and a digest of its ground truth as
``predictions.csv`` holds it (true TTC, contact frame, distance and size per frame), so a
different data release or a changed truth file shows even under the same name.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from typing import Any

import numpy as np

from ttcbench._cell import COLLISION_FRAME_TRUE, DISTANCE_TRUE, SIZE_TRUE, TTC_TRUE, Cell
from ttcbench._finished.load import LoadedRun
from ttcbench.errors import DataError

__all__ = ["check_same_suite", "failed_sequences", "sequence_fingerprints"]

#: metric options that change how a cell scores (rank_by and the bootstrap do not)
_SCORING = ("horizon_frames", "convergence_rte", "warmup_frames", "warn_ttc_s",
            "warn_min_lead_s")


def _truth_digest(cell: Cell) -> str:
    h = hashlib.sha256()
    for column in (TTC_TRUE, COLLISION_FRAME_TRUE, DISTANCE_TRUE, SIZE_TRUE):
        h.update(np.ascontiguousarray(np.nan_to_num(cell[column], nan=-1.0)).tobytes())
    return h.hexdigest()[:16]


def sequence_fingerprints(run: LoadedRun) -> dict[str, dict[str, Any]]:
    """Each sequence's source, parameters and ground-truth digest.

    A sequence without a finished cell (its source failed) has none; :func:`failed_sequences`
    names those.
    """
    out: dict[str, dict[str, Any]] = {}
    for key, cell in run.cells.items():
        if key.sequence in out:
            continue
        info = run.record.sequence(key.sequence)
        out[key.sequence] = {"source": info.plugin if info else None,
                             "params": info.params if info else None,
                             "frames": len(cell), "truth": _truth_digest(cell)}
    return out


def failed_sequences(run: LoadedRun) -> set[str]:
    """The sequences the run was configured with but has no finished cell of."""
    done = {k.sequence for k in run.cells}
    return {s.name for s in run.record.sequences if s.name not in done}


def _describe(fp: Mapping[str, Any]) -> str:
    return json.dumps(fp, sort_keys=True)[:200]


def check_same_suite(base: LoadedRun, other: LoadedRun) -> None:
    """Raise :class:`DataError` naming the first sequence or option in which the runs differ."""
    a, b = base.options.model_dump(), other.options.model_dump()
    for option in _SCORING:
        if a[option] != b[option]:
            raise DataError(f"'{other.path}' was scored with metrics.{option} = {b[option]!r}, "
                            f"'{base.path}' with {a[option]!r}: not the same suite")
    fa, fb = sequence_fingerprints(base), sequence_fingerprints(other)
    for name in sorted(set(fa) | set(fb)):
        if name not in fb or name not in fa:
            run = other if name not in fb else base
            if name in failed_sequences(run):
                continue  # configured, and every cell of it failed (its rows say so)
            raise DataError(f"sequence '{name}' is missing from '{run.path}': not the same "
                            "suite")
        if fa[name] != fb[name]:
            diff = next(k for k in fa[name] if fa[name][k] != fb[name][k])
            raise DataError(f"sequence '{name}' differs between '{base.path}' and "
                            f"'{other.path}' ({diff}: {_describe({diff: fa[name][diff]})} vs "
                            f"{_describe({diff: fb[name][diff]})}): not the same suite")
