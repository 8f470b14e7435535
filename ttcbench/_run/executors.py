"""Executors that run sequence jobs: in this process, a pool of processes, or on Dask.

Each job is deterministic and independent, so every executor gives identical cells; results
are returned in job order whatever order they finish in. Workers use one thread each for
OpenCV and BLAS, so that N workers use N cores.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from ttcbench._process.exits import exits_fail
from ttcbench._run.jobs import JobResult, SequenceJob, all_stored, run_job
from ttcbench._run.pool import WorkerPool, failed_job
from ttcbench._run.split import Pieces

__all__ = ["default_workers", "execute"]

#: how long to wait for a remote Dask scheduler, s
_DASK_CONNECT_S = 10

_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                "NUMEXPR_NUM_THREADS")


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def _init_worker() -> None:
    import cv2

    cv2.setNumThreads(1)


@contextlib.contextmanager
def _single_threaded_children() -> Iterator[None]:
    """Spawned children inherit the environment, so BLAS starts single-threaded there."""
    saved = {k: os.environ.get(k) for k in _THREAD_VARS}
    os.environ.update({k: "1" for k in _THREAD_VARS})
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def execute(jobs: Sequence[SequenceJob], workers: int,
            on_done: Callable[[JobResult], None] | None = None, *,
            executor: str = "process", address: str | None = None,
            on_frames: Callable[[str, int], None] | None = None,
            while_pooled: Callable[[], None] | None = None) -> list[JobResult]:
    """Run ``jobs`` and return their results in job order.

    ``executor="process"``: a pool of ``workers`` processes, or ``workers=0`` in this process
    (a debugger sees the plugins, but one stuck in native code, holding the GIL, can outlast
    its time limit: only a pool's watchdog, which kills the worker, stops it); ``"dask"``: on
    the Dask cluster at ``address``, or on a local cluster of ``workers`` single-threaded
    worker processes when none is given. ``while_pooled`` is called once, after the pool's
    first finished job, while the others may still run (work this process can overlap).
    """
    if executor == "dask":
        return _execute_dask(jobs, workers, on_done, address)
    # finished jobs (--resume) only load their cells: not worth starting a worker for
    here = [i for i, job in enumerate(jobs) if workers <= 0 or all_stored(job)]
    rest = [i for i in range(len(jobs)) if i not in set(here)]
    done = dict(zip(here, _serial([jobs[i] for i in here], on_done, on_frames), strict=True))
    if rest:
        # separate interpreters, not fork: a forked child inherits the locks of OpenCV's
        # and BLAS's threads and can deadlock on them
        with WorkerPool(min(max(workers, 1), len(rest))) as pool:
            done.update(zip(rest, pool.run([jobs[i] for i in rest],
                                           _then_once(on_done, while_pooled), on_frames),
                            strict=True))
    return [done[i] for i in range(len(jobs))]


def _then_once(on_done: Callable[[JobResult], None] | None,
               after: Callable[[], None] | None) -> Callable[[JobResult], None] | None:
    """``on_done``, followed the first time by ``after``."""
    if after is None:
        return on_done
    pending = [after]

    def call(result: JobResult) -> None:
        if on_done is not None:
            on_done(result)
        if pending:
            pending.pop()()
    return call


def _serial(jobs: Sequence[SequenceJob], on_done: Callable[[JobResult], None] | None,
            on_frames: Callable[[str, int], None] | None = None) -> list[JobResult]:
    results = []
    for job in jobs:
        tell = None if on_frames is None else (
            lambda k, seq=job.sequence: on_frames(seq, k))
        # a plugin's prints go to stderr: stdout holds the tables; its os._exit fails its
        # cells instead of ending this process
        with contextlib.redirect_stdout(sys.stderr), exits_fail():
            res = run_job(job, tell)
        if on_done is not None:
            on_done(res)
        results.append(res)
    return results


@contextlib.contextmanager
def _quiet_distributed() -> Iterator[None]:
    """No scheduler or nanny log lines on the terminal.

    A dead worker is reported as the failure of its sequence, in one line, as the process pool
    reports it.
    """
    loggers = [logging.getLogger(n) for n in ("distributed", "tornado", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def _execute_dask(jobs: Sequence[SequenceJob], workers: int,
                  on_done: Callable[[JobResult], None] | None,
                  address: str | None) -> list[JobResult]:
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        from ttcbench.errors import ConfigError

        raise ConfigError("--executor dask needs dask.distributed: pip install "
                          "'ttcbench[dask]'") from None
    import dask

    with contextlib.ExitStack() as stack:
        stack.enter_context(_quiet_distributed())
        # a job whose worker dies is retried once, as the process pool does (a remote
        # scheduler keeps its own setting)
        stack.enter_context(dask.config.set({"distributed.scheduler.allowed-failures": 1}))
        if address is None:
            with _single_threaded_children():
                cluster = stack.enter_context(LocalCluster(
                    n_workers=max(workers, 1), threads_per_worker=1, processes=True,
                    dashboard_address=None, silence_logs=logging.CRITICAL))
            client = stack.enter_context(Client(cluster))
        else:
            try:
                client = stack.enter_context(Client(address, timeout=_DASK_CONNECT_S))
            except (OSError, TimeoutError, ValueError) as exc:
                from ttcbench.errors import ConfigError

                why = "not an address" if isinstance(exc, ValueError) else (
                    f"no scheduler answered within {_DASK_CONNECT_S} s")
                raise ConfigError(f"--dask-address {address}: {why} ({type(exc).__name__}: "
                                  f"{str(exc).splitlines()[0] if str(exc) else ''})") from None
        client.run(_init_worker)
        return _DaskRun(client, as_completed(), jobs, on_done).results()


def _dask_job(job: SequenceJob) -> JobResult:
    """``run_job`` on a Dask worker, where a plugin's KeyboardInterrupt is no user's Ctrl-C."""
    try:
        return run_job(job)
    except (KeyboardInterrupt, SystemExit) as exc:  # the worker must live on: the job fails
        return failed_job(job, f"{type(exc).__name__} in the worker on sequence "
                               f"'{job.sequence}'")


class _DaskRun:
    """The jobs on a Dask cluster, as the process pool runs them.

    A job whose worker died twice (the scheduler retried it once) runs again one cell to a
    task (:class:`~ttcbench._run.split.Pieces`), so only the cells whose plugin kills its
    process fail; its result is joined from theirs. Its cells run one after another: the
    scheduler counts a worker's death against every task assigned to that worker, queued ones
    too, so a good cell queued behind the killing one would be failed with it.
    """

    def __init__(self, client: Any, pending: Any, jobs: Sequence[SequenceJob],
                 on_done: Callable[[JobResult], None] | None) -> None:
        self.client, self.pending, self.jobs, self.on_done = client, pending, jobs, on_done
        #: a future -> (its job, its cell's place in the cut job, or None)
        self.futures: dict[Any, tuple[int, int | None]] = {}
        self.pieces = Pieces(jobs)
        self.done: dict[int, JobResult] = {}

    def _submit(self, job: SequenceJob, i: int, cell: int | None) -> None:
        fut = self.client.submit(_dask_job, job, pure=False)
        self.futures[fut] = (i, cell)
        self.pending.add(fut)

    def results(self) -> list[JobResult]:
        for i, job in enumerate(self.jobs):
            self._submit(job, i, None)
        try:
            for fut in self.pending:
                i, cell = self.futures.pop(fut)
                self._settle(fut, i, cell)
        except BaseException:
            self.client.cancel(list(self.futures))
            raise
        return [self.done[i] for i in range(len(self.jobs))]

    def _settle(self, fut: Any, i: int, cell: int | None) -> None:
        from distributed.scheduler import KilledWorker

        job = self.jobs[i] if cell is None else self.pieces.cell(i, cell)
        try:
            res: JobResult = fut.result()
        except KilledWorker:
            cells = self.pieces.cut(i) if cell is None else None
            if cells is not None:
                self._submit(cells[0], i, 0)
                return
            res = failed_job(job, f"worker process died on sequence '{job.sequence}', twice "
                                  "(retried once on another worker)")
        if cell is not None and cell + 1 < self.pieces.size(i):
            self._submit(self.pieces.cell(i, cell + 1), i, cell + 1)
        whole = res if cell is None else self.pieces.add(i, cell, res)
        if whole is not None:
            self.done[i] = whole
            if self.on_done is not None:
                self.on_done(whole)
