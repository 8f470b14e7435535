"""Where the data lives: the shared data folder and the cache of downloaded datasets.

A leaf module (the standard library only), so that every layer can ask: the configuration
(``${TTCBENCH_DATA}``, ``${TTCBENCH_DATA_CACHE}``), the dataset commands, the conformance kit.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["cache_dir", "data_cache_dir", "data_dir"]


def cache_dir(override: Path | None = None) -> Path:
    """``--cache-dir``, else ``$TTCBENCH_DATA_CACHE``, else the user's cache (``ttcbench``)."""
    if override is not None:
        return override.expanduser().resolve()
    env = os.environ.get("TTCBENCH_DATA_CACHE")
    if env:
        return Path(env).expanduser().resolve()
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "ttcbench" / "data"


def data_cache_dir() -> Path:
    """The dataset cache of ``ttcbench data fetch`` (``$TTCBENCH_DATA_CACHE`` or the default)."""
    return cache_dir()


def data_dir(base: Path | None = None) -> Path:
    """The shared data folder: ``$TTCBENCH_DATA``, else ``../shared/data``.

    ``../shared/data`` is looked for from the current directory, then beside each folder
    above ``base`` (the config's folder), so a config finds it from wherever it is run.
    """
    env = os.environ.get("TTCBENCH_DATA")
    if env:
        return Path(env).resolve()
    here = Path("../shared/data").resolve()
    if here.is_dir() or base is None:
        return here
    for folder in (base.resolve(), *base.resolve().parents):
        beside = folder.parent / "shared" / "data"
        if beside.is_dir():
            return beside
    return here
