"""How a run executes, as one value: made once (by the CLI, a test, the bench) and passed on."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

__all__ = ["CellTimeout", "ExecOptions"]

#: a cell's time limit: seconds, ``auto`` (scaled with the frames), ``none`` (no limit) or
#: ``config`` (the config's ``run.cell_timeout_s``)
CellTimeout = float | Literal["auto", "none", "config"]


@dataclass(frozen=True, kw_only=True)
class ExecOptions:
    """How the cells of a run are executed and what is kept; none of it changes a result.

    Parameters
    ----------
    workers : int
        Worker processes; 0 runs the cells in this process (for a debugger and for tests of
        in-process plugins: no watchdog process, so a plugin stuck in native code can outlast
        its time limit there).
    executor : str
        ``process`` (a pool of ``workers`` processes, or this one) or ``dask`` (the cluster
        at ``dask_address``, else a local one with ``workers`` workers).
    dask_address : str, optional
        A Dask scheduler's address.
    cell_timeout_s : float or str
        Limit of one plugin's time on one sequence (see :data:`CellTimeout`).
    plots : bool
        Draw the plots (as the config's ``output.plots`` says).
    resume : bool
        Reuse the finished cells stored in the output folder's ``cells``.
    cache_dir : Path, optional
        Measurement cache (None: ``cache`` in the output folder).
    use_cache : bool
        Read and write the measurement cache.
    """

    workers: int = 0
    executor: Literal["process", "dask"] = "process"
    dask_address: str | None = None
    cell_timeout_s: CellTimeout = "config"
    plots: bool = True
    resume: bool = False
    cache_dir: Path | None = None
    use_cache: bool = True
