"""A plugin's parameters described from its pydantic model: name, type, default, bounds, text.

What ``ttcbench plugins NAME`` prints and what the docs' parameter tables are built from, so
neither is a hand copy of the code.
"""

from __future__ import annotations

import enum
import types
import typing
from dataclasses import dataclass
from typing import Any

import annotated_types
import pydantic
from pydantic_core import PydanticUndefined

__all__ = ["Parameter", "parameters", "parameters_markdown"]


@dataclass(frozen=True)
class Parameter:
    """One parameter of a plugin, as people read it."""

    name: str
    type: str
    default: str
    bounds: str
    description: str


def _type_text(tp: Any) -> str:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Literal:
        return " | ".join(repr(a) if isinstance(a, str) else str(a) for a in args)
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_text(a) for a in args)
    if origin is typing.Annotated:
        return _type_text(args[0])
    if origin is not None:
        inner = ", ".join(_type_text(a) for a in args if a is not Ellipsis)
        return f"{getattr(origin, '__name__', str(origin))}[{inner}]"
    if tp is type(None):
        return "None"
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return " | ".join(repr(m.value) for m in tp)
    return getattr(tp, "__name__", str(tp)).replace("typing.", "")


def _bounds(field: Any) -> str:
    words = []
    for m in field.metadata:
        for attr, sign in (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<")):
            if isinstance(m, getattr(annotated_types, attr.capitalize())):
                words.append(f"{sign} {getattr(m, attr):g}" if isinstance(getattr(m, attr),
                                                                         float)
                             else f"{sign} {getattr(m, attr)}")
        if isinstance(m, annotated_types.MinLen):
            words.append(f"at least {m.min_length} items")
        if isinstance(m, annotated_types.MaxLen):
            words.append(f"at most {m.max_length} items")
    return ", ".join(words)


def _default(field: Any) -> str:
    if field.default_factory is not None:
        value = field.default_factory()
    elif field.default is PydanticUndefined:
        return "(required)"
    else:
        value = field.default
    if isinstance(value, pydantic.BaseModel):
        value = value.model_dump(mode="json")
    if isinstance(value, enum.Enum):
        value = value.value
    text = repr(value) if isinstance(value, str) else str(value)
    return text if len(text) <= 60 else text[:57] + "..."


def parameters(params: type[pydantic.BaseModel]) -> list[Parameter]:
    """The parameters of a plugin's ``Params`` model, in declaration order."""
    return [Parameter(name, _type_text(f.annotation), _default(f), _bounds(f),
                      " ".join((f.description or "").split()))
            for name, f in params.model_fields.items()]


def parameters_markdown(params: type[pydantic.BaseModel]) -> str:
    """The parameters as a Markdown table ('no parameters' when it has none)."""
    rows = parameters(params)
    if not rows:
        return "No parameters.\n"
    lines = ["| parameter | type | default | bounds | description |", "|---|---|---|---|---|"]
    lines += [f"| `{p.name}` | {_cell(p.type)} | `{p.default}` | {p.bounds} | "
              f"{_cell(p.description)} |" for p in rows]
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")
