"""How a run executes.

The caller's options (:class:`ExecOptions`), and the same resolved against one config and
output folder (:class:`Execution`), made once and read as fields.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from ttcbench._run.schema import CellLimit

if TYPE_CHECKING:
    from ttcbench._run.resolve import RunConfig

__all__ = ["ExecOptions", "Execution"]


@dataclass(frozen=True, kw_only=True)
class ExecOptions:
    """How the cells of a run are executed and what is kept; none of it changes a result.

    The cells' time limit is part of the config (``run.cell_timeout_s``, overridden by
    ``load_config(cell_timeout_s=...)``): the sources are set up under it before a run
    starts.

    Parameters
    ----------
    workers : int
        Worker processes; 0 runs the cells in this process (for a debugger and for tests of
        in-process plugins).
    executor : str
        ``process`` (a pool of ``workers`` processes, or this one) or ``dask`` (the cluster
        at ``dask_address``, else a local one with ``workers`` workers).
    dask_address : str, optional
        A Dask scheduler's address.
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
    plots: bool = True
    resume: bool = False
    cache_dir: Path | None = None
    use_cache: bool = True


@dataclass(frozen=True, kw_only=True)
class Execution:
    """:class:`ExecOptions` resolved against a config and its output folder.

    Attributes
    ----------
    workers, executor, dask_address, resume
        As in :class:`ExecOptions`.
    cell_limit : float or str
        The cells' time limit (the config's, or the override it was loaded with).
    plots : str
        What is drawn: ``all``, ``summary`` or ``none`` (``none`` when plots are off).
    sequences_in_jobs : bool
        The jobs draw their sequence's figures, in parallel (not on Dask: its workers may
        not see the output folder; the parent draws them then).
    cache_dir : Path, optional
        The measurement cache in use (None: no cache).
    cells_dir : Path
        Where finished cells are stored.
    """

    workers: int
    executor: Literal["process", "dask"]
    dask_address: str | None
    resume: bool
    cell_limit: CellLimit
    plots: Literal["all", "summary", "none"]
    sequences_in_jobs: bool
    cache_dir: Path | None
    cells_dir: Path

    @classmethod
    def of(cls, options: ExecOptions, config: RunConfig, out_dir: Path) -> Execution:
        """The execution of ``config`` into ``out_dir`` with ``options``."""
        plots = config.output.plots if options.plots else "none"
        return cls(workers=options.workers, executor=options.executor,
                   dask_address=options.dask_address, resume=options.resume,
                   cell_limit=config.cell_limit, plots=plots,
                   sequences_in_jobs=plots == "all" and options.executor != "dask",
                   cache_dir=(options.cache_dir or out_dir / "cache") if options.use_cache
                   else None, cells_dir=out_dir / "cells")

    @property
    def use_cache(self) -> bool:
        """Measurements are read from and written to a cache."""
        return self.cache_dir is not None
