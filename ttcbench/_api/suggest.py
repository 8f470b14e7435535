"""Did-you-mean suggestions for unknown names."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["closest_first", "did_you_mean"]


def closest_first(name: str, choices: Iterable[str]) -> list[str]:
    """Return ``choices`` sorted by similarity to ``name``, the closest first."""
    pool = sorted(set(choices))
    return sorted(pool, key=lambda c: -difflib.SequenceMatcher(None, name, c).ratio())


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for a close match, else an empty string."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
