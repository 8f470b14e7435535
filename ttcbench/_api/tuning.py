"""Search spaces that plugins declare on their own parameters, for ``ttcbench tune``.

A plugin marks a parameter as tunable in its pydantic field, with :func:`tunable` as the
field's ``json_schema_extra``::

    class Params(ttcbench.SizeModelParams):
        sigma_px: float = Field(1.0, gt=0, description="measurement noise std of S', px",
                                json_schema_extra=ttcbench.tunable(0.2, 5.0, log=True))
        motion: Literal["cv", "ca"] = Field("cv", json_schema_extra=ttcbench.tunable(
            choices=["cv", "ca"]))

Every estimator is tuned by one protocol over what it declares (``ttcbench tune``); a plugin
that declares nothing is tuned over nothing, and the tune says so. The space is part of the
plugin's schema (``ttcbench plugins``), so users see what is tuned and within which bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import pydantic

__all__ = ["Dimension", "search_space", "tunable"]

_KEY = "tune"


def tunable(low: float | None = None, high: float | None = None, *, log: bool = False,
            step: float | None = None, choices: list[Any] | None = None) -> dict[str, Any]:
    """A search-space declaration, for a field's ``json_schema_extra``.

    ``low``/``high``: the range of a number (``log``: sampled on a log scale, both > 0;
    ``step``: a grid); ``choices``: the values of a categorical parameter.
    """
    if choices is not None:
        if low is not None or high is not None or not choices:
            raise ValueError("tunable: give either choices or low and high")
        return {_KEY: {"choices": list(choices)}}
    if low is None or high is None or not (math.isfinite(low) and math.isfinite(high)) \
            or not low < high:
        raise ValueError(f"tunable: need finite low < high (got {low!r}, {high!r})")
    if log and low <= 0:
        raise ValueError(f"tunable: a log scale needs low > 0 (got {low!r})")
    return {_KEY: {"low": low, "high": high, "log": log, "step": step}}


@dataclass(frozen=True)
class Dimension:
    """One tunable parameter: its name, kind and range (or choices)."""

    name: str
    kind: Literal["float", "int", "categorical"]
    low: float = math.nan
    high: float = math.nan
    log: bool = False
    step: float | None = None
    choices: tuple[Any, ...] = ()

    def describe(self) -> str:
        """``name in [low, high] (log)`` or ``name in {a, b}``, for tables and notes."""
        if self.kind == "categorical":
            return f"{self.name} in {{{', '.join(map(str, self.choices))}}}"
        scale = " (log)" if self.log else ""
        return f"{self.name} in [{self.low:g}, {self.high:g}]{scale}"


def search_space(params: type[pydantic.BaseModel]) -> list[Dimension]:
    """The tunable parameters a plugin's ``Params`` declares, in field order."""
    out = []
    for name, field in params.model_fields.items():
        extra = field.json_schema_extra
        spec = extra.get(_KEY) if isinstance(extra, dict) else None
        if not isinstance(spec, dict):
            continue
        if "choices" in spec:
            choices = spec["choices"]
            out.append(Dimension(name, "categorical", choices=tuple(
                choices if isinstance(choices, list) else [])))
            continue
        kind: Literal["float", "int"] = "int" if field.annotation is int else "float"
        step = spec.get("step")
        out.append(Dimension(name, kind, float(spec["low"]), float(spec["high"]),  # type: ignore[arg-type]
                             bool(spec.get("log")),
                             float(step) if isinstance(step, (int, float)) else None))
    return out
