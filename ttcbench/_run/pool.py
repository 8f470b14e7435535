"""A pool of worker processes that survives its workers and never outlives its parent.

Each worker is ``python -m ttcbench._run.child`` talking over its stdin and stdout (pickled,
length-prefixed messages); a plugin's own prints go to stderr. The pool:

- replaces a worker that dies (``os._exit``, an out-of-memory kill, a segfault): the job it
  was running is retried once on a fresh worker (reusing the cells it had finished); when it
  dies again the job runs one cell to a worker (:mod:`ttcbench._run.split`), each retried
  once, so only the cells whose plugin kills its process fail, with the cause named;
- stops a job that runs past its time limit (a plugin stuck in native code, beyond the reach
  of the in-process limit of :mod:`ttcbench._process.deadline`) by killing its worker, and runs
  it again one cell to a worker, so that only the stuck plugin's cells fail;
- kills every worker on Ctrl-C or any error, and waits for them, so no process is left behind;
- starts workers with SIGINT ignored (Ctrl-C is the parent's to handle), and each worker
  exits by itself within a second when its parent dies (it watches its parent's pid and its
  stdin).
"""

from __future__ import annotations

import contextlib
import os
import pickle
import selectors
import signal
import struct
import subprocess
import sys
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import IO, Any

from ttcbench._cell import CellKey
from ttcbench._run.jobs import CellFailure, JobResult, SequenceJob
from ttcbench._run.split import Pieces

__all__ = ["WorkerPool", "failed_job", "read_message", "write_message"]

_HEADER = struct.Struct("<Q")
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                "NUMEXPR_NUM_THREADS")


def write_message(fh: IO[bytes], obj: Any) -> None:
    """Send one pickled object."""
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    fh.write(_HEADER.pack(len(data)))
    fh.write(data)
    fh.flush()


def read_message(fh: IO[bytes] | int) -> Any:
    """Receive one pickled object (EOFError when the other side is gone).

    ``fh`` is a file, or a file descriptor read without a buffer: the pool waits on its
    workers' pipes with a selector, which cannot see a second message already pulled into a
    file's buffer with the first (a job's last progress message and its result, written a
    moment apart, and the pool waited for a result it had).
    """
    read = (lambda n: _read_fd(fh, n)) if isinstance(fh, int) else fh.read
    head = read(_HEADER.size)
    if len(head) < _HEADER.size:
        raise EOFError
    (n,) = _HEADER.unpack(head)
    data = read(n)
    if len(data) < n:
        raise EOFError
    return pickle.loads(data)


def _read_fd(fd: int, n: int) -> bytes:
    """``n`` bytes from ``fd`` (fewer at the end of the input)."""
    parts, got = [], 0
    while got < n:
        chunk = os.read(fd, n - got)
        if not chunk:
            break
        parts.append(chunk)
        got += len(chunk)
    return b"".join(parts)


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _cause(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


@dataclass
class _Worker:
    proc: subprocess.Popen[bytes]
    job: int | None = None
    started: float = 0.0


def failed_job(job: SequenceJob, message: str) -> JobResult:
    """Every cell of ``job`` failed for one reason (no traceback: the process is gone)."""
    out = JobResult(job.sequence)
    out.failures = [CellFailure(CellKey(job.sequence, s.label, m.label), "worker process",
                                message, message + "\n")
                    for s in job.segmenters for m in job.models]
    return out


class _Book:
    """The pool's accounts: what is queued, each entry's deaths, which results are in.

    Entries ``0..len(jobs)-1`` are the jobs; a job whose worker died twice, or was stopped at
    its limit, is replaced by entries for its cells (:class:`~ttcbench._run.split.Pieces`),
    and its result is joined from theirs when the last is in.
    """

    def __init__(self, jobs: Sequence[SequenceJob],
                 on_done: Callable[[JobResult], None] | None) -> None:
        self.jobs, self.on_done = jobs, on_done
        self.current = list(jobs)
        #: the cell entries: entry -> (its job, its cell's place)
        self.cell_of: dict[int, tuple[int, int]] = {}
        self.deaths = [0] * len(jobs)
        self.queue: deque[int] = deque(range(len(jobs)))
        self.pieces = Pieces(jobs)
        self.done: dict[int, JobResult] = {}

    def complete(self) -> bool:
        return len(self.done) == len(self.jobs)

    def results(self) -> list[JobResult]:
        return [self.done[i] for i in range(len(self.jobs))]

    def died(self, i: int, code: int | None) -> None:
        """Entry ``i``'s worker died: run it again, then cell by cell, then fail it."""
        self.deaths[i] += 1
        job = self.current[i]
        if self.deaths[i] == 1:  # once more, reusing the cells it had finished
            self.current[i] = replace(job, resume=job.cells_dir is not None)
            self.queue.appendleft(i)
        elif not self._cut(i):
            self.finish(i, failed_job(job, f"worker process died ({_cause(code)}) on "
                                           f"sequence '{job.sequence}', twice"))

    def overdue(self, i: int, message: str) -> None:
        """Entry ``i``'s worker was stopped at its limit: run it cell by cell, or fail it."""
        if not self._cut(i):
            self.finish(i, failed_job(self.current[i], message))

    def _cut(self, i: int) -> bool:
        """Queue job ``i`` again one cell to an entry; False for a cell's entry or job."""
        cells = self.pieces.cut(i) if i < len(self.jobs) else None
        if cells is None:
            return False
        first = len(self.current)
        self.current += cells
        self.deaths += [0] * len(cells)
        self.cell_of.update({first + c: (i, c) for c in range(len(cells))})
        self.queue.extendleft(reversed(range(first, len(self.current))))
        return True

    def finish(self, i: int, res: JobResult) -> None:
        """Entry ``i`` is done: its job is, unless it is a cell whose job has more to come."""
        top, c = self.cell_of.pop(i, (i, None))
        whole = res if c is None else self.pieces.add(top, c, res)
        if whole is not None:
            self.done[top] = whole
            if self.on_done is not None:
                self.on_done(whole)


class WorkerPool:
    """``size`` worker processes running :class:`SequenceJob` s (use as a context manager)."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.workers: list[_Worker] = []
        self.selector = selectors.DefaultSelector()

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close(graceful=exc[0] is None)

    def _spawn(self) -> _Worker:
        env = {**os.environ, **{k: "1" for k in _THREAD_VARS}}
        proc = subprocess.Popen([sys.executable, "-m", "ttcbench._run.child", str(os.getpid())],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env,
                                preexec_fn=_ignore_sigint)
        worker = _Worker(proc)
        self.workers.append(worker)
        return worker

    def _retire(self, worker: _Worker) -> None:
        """Kill (if needed) and reap a worker, and forget it."""
        if worker.proc.stdout is not None:
            with contextlib.suppress(KeyError, ValueError):
                self.selector.unregister(worker.proc.stdout)
        if worker.proc.poll() is None:
            worker.proc.kill()
        worker.proc.wait()
        for fh in (worker.proc.stdin, worker.proc.stdout):
            if fh is not None:
                with contextlib.suppress(OSError):
                    fh.close()
        self.workers.remove(worker)

    def _start(self, worker: _Worker, i: int, job: SequenceJob) -> bool:
        assert worker.proc.stdin is not None and worker.proc.stdout is not None
        try:
            write_message(worker.proc.stdin, (i, job))
        except (BrokenPipeError, OSError):
            return False
        worker.job, worker.started = i, time.monotonic()
        self.selector.register(worker.proc.stdout, selectors.EVENT_READ, worker)
        return True

    def run(self, jobs: Sequence[SequenceJob], on_done: Callable[[JobResult], None] | None = None,
            on_frames: Callable[[str, int], None] | None = None) -> list[JobResult]:
        """Run ``jobs``; results in job order whatever happens to the workers.

        ``on_frames(sequence, k)`` hears how many frames of a sequence were read so far.
        """
        book = _Book(jobs, on_done)
        while not book.complete():
            while book.queue and sum(w.job is not None for w in self.workers) < self.size:
                idle = next((w for w in self.workers if w.job is None), None) or self._spawn()
                i = book.queue.popleft()
                if not self._start(idle, i, book.current[i]):
                    self._retire(idle)
                    book.queue.appendleft(i)
            for key, _ in self.selector.select(timeout=0.5):
                worker: _Worker = key.data
                assert worker.job is not None and worker.proc.stdout is not None
                i = worker.job
                try:
                    tag, payload = read_message(worker.proc.stdout.fileno())
                except (EOFError, OSError, pickle.UnpicklingError, ValueError, TypeError):
                    self.selector.unregister(worker.proc.stdout)
                    code = worker.proc.wait()
                    self._retire(worker)
                    book.died(i, code)
                    continue
                if tag == "frames":
                    if on_frames is not None:
                        on_frames(book.current[i].sequence, int(payload))
                    continue
                self.selector.unregister(worker.proc.stdout)
                worker.job = None
                book.finish(i, payload)
            self._stop_overdue(book)
        return book.results()

    def _stop_overdue(self, book: _Book) -> None:
        now = time.monotonic()
        for worker in list(self.workers):
            if worker.job is None:
                continue
            job = book.current[worker.job]
            if job.cell_timeout_s is None:
                continue
            # every plugin's limit, and one more for reading the frames and writing the cells
            limit = job.cell_timeout_s * (len(job.segmenters) + len(job.models) + 1)
            if now - worker.started > limit:
                i = worker.job
                self._retire(worker)
                book.overdue(i, f"timed out: the worker was stopped after {limit:g} s on "
                                f"sequence '{job.sequence}' (a plugin stuck outside Python?)")

    def close(self, graceful: bool = True) -> None:
        """Stop every worker: ask idle ones to exit, kill the rest; reap them all."""
        for worker in list(self.workers):
            if graceful and worker.job is None and worker.proc.stdin is not None:
                try:
                    worker.proc.stdin.close()  # end of input: the worker exits
                    worker.proc.wait(timeout=5)
                except (OSError, subprocess.TimeoutExpired):
                    pass
            self._retire(worker)
        self.selector.close()
