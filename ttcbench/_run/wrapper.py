"""A source that stands in for another: everything it does not override is the other's."""

from __future__ import annotations

from typing import Any

from ttcbench._api.interfaces import Source

__all__ = ["SourceWrapper", "innermost"]


class SourceWrapper:
    """Wraps ``source`` (as ``inner``); attributes it does not define are ``inner``'s.

    The stand-ins of a run (every N-th frame, the tune's stored frames) keep the source's
    name, target, notes and ground truth unless they restate them, and pickle (the pool sends
    sources to its workers).
    """

    def __init__(self, source: Source) -> None:
        self.inner = source

    def __getattr__(self, name: str) -> Any:
        # while unpickling, ``inner`` is not set yet: no recursion through it
        if name == "inner" or name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.inner, name)

    def __len__(self) -> int:
        return len(self.inner)


def innermost(source: Any) -> Any:
    """The source that wrappers (stored frames, every N-th frame) stand in for."""
    while isinstance(source, SourceWrapper):
        source = source.inner
    return source
