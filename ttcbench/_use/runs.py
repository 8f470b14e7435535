"""Benchmark runs from Python: run a suite, load a finished run, read its tables as DataFrames.

:func:`run` is ``ttcbench run`` (the same config checks, selection, ``--set`` edits and
outputs); :func:`load_run` reads any finished run folder (a run, a merged board, the
committed ``results/NAME``). A :class:`Run` serves the record, the typed board, the per-frame
predictions and per-sequence table as pandas DataFrames, the plots, and the plugins of any
row of its board (``ttcbench.Pipeline.from_run`` runs them).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ttcbench._finished.load import predictions_file
from ttcbench._record import PluginEntry, RunRecord, read_record
from ttcbench._score.board import Board, BoardRow, read_board
from ttcbench.errors import DataError

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["Run", "load_run", "run"]


@dataclass(frozen=True)
class Run:
    """A finished run folder.

    Attributes
    ----------
    path : Path
        The folder.
    record : RunRecord
        ``run.json``: the config, plugins with parameters and versions, timings.
    board : Board
        The leaderboard as typed rows (:class:`~ttcbench._score.board.BoardRow`), best first.
    """

    path: Path
    record: RunRecord
    board: Board

    @property
    def best(self) -> BoardRow:
        """The first row of the board (refused when nothing was ranked)."""
        if not self.board.ranked or not len(self.board):
            raise DataError(f"{self.path}: nothing is ranked (no ground truth): no best pair")
        return self.board[0]

    def leaderboard(self) -> pd.DataFrame:
        """The board as a DataFrame, one row per pair, the columns of ``leaderboard.csv``."""
        import pandas as pd

        cols = self.board.columns()
        return pd.DataFrame([[r.get(c) for c in cols] for r in self.board], columns=cols)

    def predictions(self) -> pd.DataFrame:
        """Every frame of every cell (``predictions.parquet``, else ``predictions.csv``)."""
        import pandas as pd

        path = predictions_file(self.path)
        return pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)

    def per_sequence(self) -> pd.DataFrame:
        """``per_sequence.csv``: every metric of every sequence x segmenter x model."""
        import pandas as pd

        path = self.path / "per_sequence.csv"
        if not path.is_file():
            raise DataError(f"{self.path}: no per_sequence.csv")
        return pd.read_csv(path)

    @property
    def plots(self) -> list[Path]:
        """The run's figures."""
        folder = self.path / "plots"
        return sorted(p for p in folder.glob("*") if p.suffix in (".png", ".jpg")) \
            if folder.is_dir() else []

    def pair(self, rank: int = 1) -> tuple[PluginEntry, PluginEntry]:
        """The segmenter and model entries (plugin, parameters) of the pair at ``rank``."""
        rows = [r for r in self.board if r.status == "ok"]
        if not self.board.ranked or not 1 <= rank <= len(rows):
            raise DataError(f"{self.path}: no rank {rank} on the board (it ranks "
                            f"{len(rows) if self.board.ranked else 0} pair(s))")
        row = rows[rank - 1]
        return _entry(self.record.segmenters, row.segmenter), \
            _entry(self.record.models, row.model)


def _entry(entries: Sequence[PluginEntry], label: str) -> PluginEntry:
    for e in entries:
        if e.label == label:
            return e
    raise DataError(f"run.json names no plugin labelled '{label}'")


def load_run(folder: str | Path) -> Run:
    """A finished run folder: its ``run.json`` and board (``metrics.json``)."""
    path = Path(folder)
    if not (path / "run.json").is_file():
        raise DataError(f"{path}: not a finished run (no run.json)")
    return Run(path, read_record(path / "run.json"), read_board(path))


def run(config: str | Path, *, sequences: Sequence[str] = (), segmenters: Sequence[str] = (),
        models: Sequence[str] = (), set: Sequence[str] = (),
        out: str | Path | None = None, workers: int = 0, plots: bool = True,
        quiet: bool = True) -> Run:
    """Run a config file or a shipped suite, as ``ttcbench run`` does; returns the run.

    Parameters
    ----------
    config : str or Path
        A YAML file or a shipped suite's name (``quick``, ``paper``, ...).
    sequences, segmenters, models : sequence of str
        Shell patterns that keep the items they match (``--sequences`` & co.).
    set : sequence of str
        ``KEY.PATH=VALUE`` edits (``--set``).
    out : str or Path, optional
        The output folder (default: ``runs/<name>-<date>-<time>``).
    workers : int
        Worker processes (0: in this process).
    plots : bool
        Draw the plots.
    quiet : bool
        No warnings on stderr (they are in ``run.json``'s notes either way).
    """
    import contextlib
    import io
    import sys

    from ttcbench._api.host import load_plugins
    from ttcbench._run.options import ExecOptions
    from ttcbench._run.outdir import default_out
    from ttcbench._run.resolve import load_config
    from ttcbench._run.runner import run as run_config
    from ttcbench._run.select import Selection
    from ttcbench._run.suites import config_path

    host = load_plugins()
    cfg = load_config(config_path(str(config)), host, overrides=list(set),
                      selection=Selection(tuple(sequences), tuple(segmenters), tuple(models)))
    folder = Path(out) if out is not None else default_out(cfg.name)
    quiet_err = contextlib.redirect_stderr(io.StringIO()) if quiet else \
        contextlib.nullcontext(sys.stderr)
    with quiet_err:
        run_config(cfg, folder, ExecOptions(workers=workers, plots=plots),
                   versions=host.versions())
    return load_run(folder)
