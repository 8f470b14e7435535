"""Typed, validated plugin parameters.

A plugin declares its options as a subclass of :class:`Params` (a frozen pydantic model that
forbids unknown keys); every field needs a default so that ``{}`` is always valid::

    class Params(ttcbench.Params):
        q: float = Field(1e-4, ge=0, description="process noise variance, rad^2 per frame")
"""

from __future__ import annotations

import typing
from typing import Any, TypeVar

import pydantic
from pydantic_core import PydanticCustomError

from ttcbench._api.suggest import did_you_mean
from ttcbench.errors import ParamError

__all__ = ["Params", "format_validation_error", "schema_error", "validate_params"]

P = TypeVar("P", bound="Params")


class Params(pydantic.BaseModel):
    """Base of every plugin's parameter set: keyword-only, typed, immutable, no unknown keys."""

    # inf and nan are never a sensible parameter ('fps: .inf' would pass a > 0 check)
    # a non-finite value an ``Any`` field holds stays a number when dumped (run.json)
    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, validate_default=True,
                                       allow_inf_nan=False, ser_json_inf_nan="constants")


_CONSTRAINTS = {
    "greater_than": "> {gt}",
    "greater_than_equal": ">= {ge}",
    "less_than": "< {lt}",
    "less_than_equal": "<= {le}",
}


def _num(value: Any) -> Any:
    return f"{value:g}" if isinstance(value, float) else value


def _model_at(cls: type[pydantic.BaseModel], path: tuple[Any, ...]) -> type | None:
    """The nested model class that a validation location points into."""
    current: Any = cls
    for part in path:
        if isinstance(part, int):
            continue  # a list index: the element type was unwrapped already
        field = getattr(current, "model_fields", {}).get(part)
        if field is None:
            return None
        current = _unwrap(field.annotation)
    return current if isinstance(current, type) else None


def _unwrap(annotation: Any) -> Any:
    for arg in (typing.get_args(annotation) or (annotation,)):
        if isinstance(arg, type) and issubclass(arg, pydantic.BaseModel):
            return arg
        inner = typing.get_args(arg)
        if inner:
            found = _unwrap(arg)
            if isinstance(found, type):
                return found
    return annotation


def _section(cls: type[pydantic.BaseModel],
             loc: tuple[Any, ...]) -> tuple[type[pydantic.BaseModel], int] | None:
    """The innermost nested model that ``loc`` points into, and where its keys start."""
    for at in range(len(loc) - 1, 0, -1):
        owner = _model_at(cls, loc[:at])
        if isinstance(owner, type) and issubclass(owner, pydantic.BaseModel):
            return owner, at
    return None


def schema_error(message: str) -> PydanticCustomError:
    """A validation error with a message of its own; ``{where}`` in it becomes the key path."""
    return PydanticCustomError("ttcbench", message)


def _path(loc: tuple[Any, ...]) -> str:
    """``('sequences', 0, 'name')`` -> ``sequences[0].name``."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _describe(err: dict[str, Any], cls: type[pydantic.BaseModel], sections: bool = False) -> str:
    full = _path(tuple(err["loc"]))
    got = err.get("input")
    kind = err["type"]
    ctx = err.get("ctx") or {}
    if kind == "ttcbench":
        return str(err["msg"]).replace("{where}", full)
    if sections:
        split = _section(cls, tuple(err["loc"]))
        if split is not None:
            # "metrics: 'horizon_frames' must be >= 1": the block, then the key inside it
            section, at = split
            inner = {**err, "loc": tuple(err["loc"][at:])}
            return f"{_path(tuple(err['loc'][:at]))}: {_describe(inner, section)}"
    loc = full or "value"
    if kind == "missing":
        return f"missing required key '{loc}'"
    if kind == "too_short" and ctx.get("min_length") == 1:
        return f"'{loc}' must be a non-empty list (got {got!r})"
    if kind == "extra_forbidden":
        owner = _model_at(cls, tuple(err["loc"][:-1]))
        fields = list(getattr(owner, "model_fields", {}))
        hint = did_you_mean(str(err["loc"][-1]), fields)
        return f"unknown key '{loc}'{hint}; expected one of: {', '.join(fields) or '(none)'}"
    if kind in _CONSTRAINTS:
        bound = _CONSTRAINTS[kind].format(**{k: _num(v) for k, v in ctx.items()})
        return f"'{loc}' must be {bound} (got {got!r})"
    msg = str(err["msg"]).removeprefix("Value error, ")
    if not full and kind == "value_error":  # a check across options: its message says it all
        return msg
    # a validator's own message may say what it got already: "(got 0) (got 0)" otherwise
    tail = "" if "(got " in msg else f" (got {got!r})"
    key = f"'{err['loc'][-1]}'" if err["loc"] else ""
    if key and msg.startswith(key):  # it names its key itself: "'x': 'x' must be" otherwise
        return f"'{loc}'{msg[len(key):]}{tail}"
    return f"'{loc}': {msg[:1].lower()}{msg[1:]}{tail}"


def format_validation_error(exc: pydantic.ValidationError, cls: type[pydantic.BaseModel],
                            sections: bool = False) -> str:
    """Turn a pydantic error into ``'fps' must be > 0 (got -3)``-style lines.

    With ``sections`` (a whole document), an error inside a nested block names the block
    first: ``metrics: 'horizon_frames' must be >= 1 (got 0)``. Only the first error is kept
    then, since later ones are often consequences of it; an unknown key comes first (a
    misspelt ``segmentrs`` is why ``segmenters`` is missing).
    """
    # a misspelt key first: it is why the key it was meant to be is missing
    errors = sorted((dict(e) for e in exc.errors()), key=lambda e: e["type"] != "extra_forbidden")
    if sections:
        errors = errors[:1]
    return "; ".join(_describe(e, cls, sections) for e in errors)


def validate_params(cls: type[P], data: Any, *, where: str) -> P:
    """Validate ``data`` against ``cls``, raising :class:`ParamError` prefixed with ``where``."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParamError(f"{where}: parameters must be a mapping (got {type(data).__name__})")
    try:
        return cls.model_validate(data)
    except pydantic.ValidationError as exc:
        raise ParamError(f"{where}: {format_validation_error(exc, cls)}") from None
