"""The output folder as one consistent set: locked while in use, fingerprinted, never stale.

- **Lock**: a run (or ``ttcbench report``) holds an exclusive ``flock`` on ``OUT/.lock`` for
  its whole duration; a second one fails at once (exit 2) naming the holder's pid and start.
  The kernel drops the lock when the holder exits, however it exits.
- **Fingerprint**: ``OUT/.ttcbench-config.json`` records the configuration the folder's cells
  came from (everything but ``output``, ``run`` and ``description``). ``--resume`` on a
  different configuration is refused (exit 2) naming the first setting that differs.
- **No stale outputs**: once its cells are computed, a new run removes the tables and records
  an earlier run left (the files ttcbench writes, by name; nothing else) and the figures of
  sequences and segmenters it does not have; ``run.json`` is written last, so a folder
  without it holds a run that did not finish. The finished cells (``cells/``) are kept: they
  are keyed by content, so they can only be reused by a run that computes the same thing.
- **Nothing lost on bad input**: the folder is created and written to before any work; a run
  that then fails on bad input (exit 2) removes a folder it created and restores the
  fingerprint of one it did not, so an earlier run's results stay as they were.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import socket
import tempfile
import time
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from ttcbench._files import atomic_write_text
from ttcbench.errors import ConfigError, OutputError, TTCBenchError

__all__ = ["OUTPUT_FILES", "OutputFolder", "default_out", "first_difference"]

#: what a run writes at the top of its folder (removed before a new run writes its own)
OUTPUT_FILES = ("predictions.parquet", "predictions.csv", "leaderboard.csv", "leaderboard.md",
                "metrics.json", "summary.txt", "per_sequence.csv",
                "timings.csv", "run.json", "errors.log", "scenarios.md", "forecasts.md",
                "segmenters.csv", "segmenters.md", "warnings.csv", "warnings.md",
                "warnings_per_sequence.csv", "report.html")
#: the folders a run keeps in its folder
OUTPUT_FOLDERS = ("cells", "cache", "plots")
_FINGERPRINT = ".ttcbench-config.json"
#: config sections that do not change what the cells hold
_NOT_CONTENT = ("output", "run", "description")


def first_difference(a: Any, b: Any, path: str = "") -> str | None:
    """The first key path where two JSON-like values differ (``models[1].params.jerk``)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b), key=str):
            where = f"{path}.{key}" if path else str(key)
            if key not in a or key not in b:
                return where
            found = first_difference(a[key], b[key], where)
            if found:
                return found
        return None
    if isinstance(a, list) and isinstance(b, list):
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            found = first_difference(x, y, f"{path}[{i}]")
            if found:
                return found
        return None if len(a) == len(b) else f"{path}[{min(len(a), len(b))}]"
    return None if a == b else (path or "(the whole config)")


class OutputFolder:
    """``with OutputFolder(out) as folder: folder.begin(config, resume)`` around a run."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._lock: IO[str] | None = None
        self.created = False
        self._previous: str | None = None

    def __enter__(self) -> OutputFolder:
        self.created = not self.path.exists()
        self._make_writable()
        self._acquire()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        # bad input leaves nothing half-written; an output that failed after the cells keeps
        # them (OutputError): they are the run's work, and --resume finishes from them
        if kind is not None and issubclass(kind, TTCBenchError) and not issubclass(
                kind, OutputError):
            if self.created:
                shutil.rmtree(self.path, ignore_errors=True)
            elif self._previous is not None:
                atomic_write_text(self.path / _FINGERPRINT, self._previous)
        if self._lock is not None:
            self._lock.close()  # releases the flock
            self._lock = None

    def _make_writable(self) -> None:
        where = f"output folder '{self.path}'"
        if self.path.exists() and not self.path.is_dir():
            raise ConfigError(f"{where} exists and is not a directory")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=self.path):
                pass
        except OSError as exc:
            raise ConfigError(f"cannot write to {where}: {exc.strerror or exc}") from None

    def _acquire(self) -> None:
        fh = (self.path / ".lock").open("a+")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            holder = fh.read().strip() or "another process"
            fh.close()
            raise ConfigError(f"output folder '{self.path}' is in use by another ttcbench run "
                              f"({holder}); wait for it or choose another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"pid {os.getpid()} on {socket.gethostname()}, since "
                 f"{time.strftime('%Y-%m-%d %H:%M:%S')}")
        fh.flush()
        self._lock = fh

    def _recorded(self) -> dict[str, Any] | None:
        try:
            self._previous = (self.path / _FINGERPRINT).read_text()
            data = json.loads(self._previous)
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) else None

    def begin(self, config: dict[str, Any], resume: bool) -> None:
        """Check ``--resume`` against the recorded config, and record this run's.

        A name the run writes that holds something of the other kind (a folder named
        ``predictions.csv``, a file named ``cells``) is refused here, before any work: it
        failed after every cell had run, or blamed the source.
        """
        self._check_names()
        mine = {k: v for k, v in config.items() if k not in _NOT_CONTENT}
        before = self._recorded()
        if resume and before is not None and before != mine:
            raise ConfigError(f"--resume: '{self.path}' holds a run of a different config "
                              f"(first difference: {first_difference(before, mine)}); run "
                              "without --resume to start over")
        atomic_write_text(self.path / _FINGERPRINT, json.dumps(mine, indent=1, sort_keys=True,
                                                               default=str))

    def _check_names(self) -> None:
        for names, kind, ok, why in (
                (OUTPUT_FILES, "a regular file", Path.is_file, "a folder or a device where "
                 "the run writes it"),
                (OUTPUT_FOLDERS, "a folder", Path.is_dir, "the run keeps its cells, cache and "
                 "plots in folders of these names")):
            for name in names:
                path = self.path / name
                if path.exists() and not ok(path):
                    raise ConfigError(f"--out '{self.path}': '{name}' is not {kind} ({why}); "
                                      "remove it or give another folder")

    def clear_stale(self, figures: set[str] | None, summary: bool = True) -> None:
        """Remove an earlier run's tables and records, and the figures not in ``figures``.

        ``figures``: the file-name stems of this run's sequence figures (None: no sequence
        figures, as with ``plots: summary`` or ``none``); without ``summary`` (``plots:
        none``) the summary figures go too, so that report.html embeds none of another run.
        """
        for name in OUTPUT_FILES:
            with contextlib.suppress(FileNotFoundError):
                (self.path / name).unlink()
        plots = self.path / "plots"
        if not plots.is_dir():
            return
        for path in plots.iterdir():
            stem = path.name.lstrip(".").removesuffix(".key")  # .NAME.png.key: a cache stamp
            stem = stem.removesuffix(".png").removesuffix(".jpg")
            sequence_figure = "__" in stem
            if (sequence_figure and (figures is None or stem not in figures)) or (
                    not sequence_figure and not summary):
                with contextlib.suppress(OSError):
                    path.unlink()


def default_out(name: str, now: float | None = None) -> Path:
    """``runs/<name>-<YYYYmmdd-HHMMSS>`` in the current folder: never inside ``results/``.

    A second run in the same second gets ``-2`` (and so on): runs never share a folder.
    """
    stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(now))
    out = Path("runs") / f"{name}-{stamp}"
    n = 2
    while out.exists():
        out, n = Path("runs") / f"{name}-{stamp}-{n}", n + 1
    return out
