"""Running warning policies over the stored estimates of cells.

A policy (:class:`~ttcbench.Policy`) sees the estimates a size model produced, frame by frame;
they are rebuilt from the cell's columns (the same values ``predictions.csv`` holds), so the
warnings of any policy can be computed, or recomputed by ``ttcbench report``, without running
a model again. A policy that raises, or returns something other than a bool, fails its own
rows only, with a message naming it, the cell and the frame.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.contract import check_decision
from ttcbench._api.interfaces import Policy
from ttcbench._api.values import Estimate
from ttcbench._cell import (
    COLLISION_FRAME_HI,
    COLLISION_FRAME_LO,
    COLLISION_FRAME_PRED,
    FRAME,
    INTERVAL_LEVEL,
    SIZE,
    SIZE_ACCEL,
    SIZE_RATE,
    TTC_HI,
    TTC_LO,
    TTC_PRED,
    Cell,
    CellKey,
    Cells,
    Column,
    columns_of,
)
from ttcbench._process.isolated import IsolatedError, call_isolated_each
from ttcbench.errors import PluginContractError

__all__ = [
    "PolicyMaker",
    "PolicyRunError",
    "Warnings",
    "estimates",
    "first_warnings",
    "policy_timeout_s",
    "policy_warnings",
    "run_policy",
]

#: builds a policy for a sequence's frame rate
PolicyMaker = Callable[[float], Policy]
#: each cell's per-frame warnings by one policy
Warnings = Mapping[CellKey, NDArray[np.bool_]]


class PolicyRunError(IsolatedError):
    """A policy raised or broke its contract; the message names it, the cell and the frame."""


def _interval(lo: float, hi: float, offset: float = 0.0) -> tuple[float, float] | None:
    if math.isnan(lo) or math.isnan(hi):
        return None
    return lo - offset, hi - offset


def _extra_columns() -> tuple[Column, ...]:
    """The estimate columns a size model reports in ``Estimate.extra``: no field of Estimate."""
    fields = {f.name for f in dataclasses.fields(Estimate)}
    return tuple(c for c in columns_of("estimate") if c.get is None and c.name not in fields)


def estimates(cell: Cell) -> Iterator[Estimate]:
    """The model's estimate of each frame, rebuilt from the cell's columns.

    ``contact_in`` is the runner's forecast contact in frames from now (inf: none within the
    horizon, nan before the model has a TTC); the contact interval is relative to the frame.
    ``extra`` holds every estimate column of the cell registry that is no field of
    :class:`~ttcbench.Estimate` (a model's regime and its probability, ...), where it is
    defined on the frame.
    """
    cols = [cell[c].tolist() for c in (FRAME, SIZE, SIZE_RATE, TTC_PRED, COLLISION_FRAME_PRED,
                                       TTC_LO, TTC_HI, COLLISION_FRAME_LO, COLLISION_FRAME_HI,
                                       INTERVAL_LEVEL, SIZE_ACCEL)]
    extra_cols = [(c.name, cell[c].tolist()) for c in _extra_columns()]
    for i, (k, size, rate, ttc, coll, lo, hi, clo, chi, level, accel) in enumerate(
            zip(*cols, strict=True)):
        contact = coll - k if not math.isnan(coll) else (math.nan if math.isnan(ttc)
                                                         else math.inf)
        extra = {name: values[i] for name, values in extra_cols if not math.isnan(values[i])}
        yield Estimate(size=size, size_rate=rate, ttc_frames=ttc, contact_in=contact,
                       ttc_interval=_interval(lo, hi), contact_interval=_interval(clo, chi, k),
                       level=level if 0 < level < 1 else 0.9, size_accel=accel, extra=extra)


def run_policy(policy: Policy, cell: Cell, label: str) -> NDArray[np.bool_]:
    """The per-frame warnings of ``policy`` on ``cell`` (raises :class:`PolicyRunError`)."""
    where = f"policy '{label}' on {'/'.join(cell.key)}"
    out = np.zeros(len(cell), bool)
    try:
        policy.reset()
    except BaseException as exc:
        if isinstance(exc, KeyboardInterrupt):
            raise
        raise PolicyRunError(f"{where} failed in reset(): {_what(exc)}") from exc
    for k, est in enumerate(estimates(cell)):
        try:
            decision: Any = policy.decide(est)
        except BaseException as exc:  # a third-party plugin may raise anything
            if isinstance(exc, KeyboardInterrupt):
                raise
            raise PolicyRunError(f"{where} failed on frame {k}: {_what(exc)}") from exc
        try:
            out[k] = check_decision(decision, where, k)
        except PluginContractError as exc:
            raise PolicyRunError(str(exc)) from None
    return out


def _what(exc: BaseException) -> str:
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r})"
    return f"{type(exc).__name__}: {exc}"


def policy_timeout_s(cells: Cells) -> float:
    """A policy's time for a run's cells: 60 s plus 100 us per frame (it decides in a few)."""
    return 60.0 + 1e-4 * sum(len(c) for c in cells.values())


def _one_policy(label: str, make: PolicyMaker, cells: Cells) -> dict[CellKey, NDArray[np.bool_]]:
    """One policy's warnings on every cell (one instance per frame rate, reset per cell)."""
    by_fps: dict[float, Policy] = {}
    mine: dict[CellKey, NDArray[np.bool_]] = {}
    for key, cell in cells.items():
        policy = by_fps.get(cell.meta.fps)
        if policy is None:
            try:
                policy = by_fps[cell.meta.fps] = make(cell.meta.fps)
            except (ValueError, TypeError) as exc:
                raise PolicyRunError(f"policy '{label}' could not be built: {exc}") from exc
            except BaseException as exc:
                if isinstance(exc, KeyboardInterrupt):
                    raise
                raise PolicyRunError(f"policy '{label}' could not be built: "
                                     f"{_what(exc)}") from exc
        mine[key] = run_policy(policy, cell, label)
    return mine


def policy_warnings(cells: Cells, policies: Sequence[tuple[str, PolicyMaker]]
                    ) -> tuple[dict[str, Warnings], dict[str, str]]:
    """Every policy's warnings on every cell, and the failure of each policy that failed.

    Each policy runs in a child process of its own (:mod:`ttcbench._process.isolated`), side
    by side with the others, with a time limit (:func:`policy_timeout_s`): one that raises,
    breaks its contract, exits, dies or hangs fails its own rows only, with one line naming
    it. A failed policy has no warnings; its message is the first failure's.
    """
    warn: dict[str, Warnings] = {}
    failed: dict[str, str] = {}
    answers = call_isolated_each([(partial(_one_policy, label, make, cells), f"policy '{label}'")
                                  for label, make in policies],
                                 timeout_s=policy_timeout_s(cells))
    for (label, _), answer in zip(policies, answers, strict=True):
        if isinstance(answer, IsolatedError):
            failed[label] = str(answer)
        else:
            warn[label] = answer
    return warn, failed


def first_warnings(warn: Mapping[str, Warnings], order: Sequence[str]) -> Warnings | None:
    """The warnings of the first policy of ``order`` (None: none listed, or it failed)."""
    return warn.get(order[0]) if order else None
