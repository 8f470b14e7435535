"""Third-party code called where the tables are written, in a child process of its own.

Policies decide on the stored estimates when a run's tables are written, in the process that
writes them. A policy that calls ``os._exit`` or ``sys.exit``, segfaults or hangs would end
or hang the whole run there; :func:`call_isolated` runs it in a forked child instead (the
cells are inherited, not copied; only the small result comes back through a pipe) with a time
limit, and reports any way the child fails as :class:`IsolatedError` with one line. The
child's stdout is its stderr, so a plugin's prints cannot mix into the tables printed on
stdout. Where ``fork`` is not the platform's way (macOS, Windows) the call runs in this
process, guarded against exceptions only.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

__all__ = ["IsolatedError", "UnpicklableResultError", "call_isolated", "call_isolated_each"]

T = TypeVar("T")


class IsolatedError(Exception):
    """The isolated call raised, exited, died or ran out of time; the message says which."""


class UnpicklableResultError(IsolatedError):
    """The isolated call finished, but what it returned cannot come back through the pipe."""


def _forks() -> bool:
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def _child(fn: Callable[[], Any], send: Any, passes: tuple[type[BaseException], ...]) -> None:
    os.dup2(2, 1)  # a plugin's prints go to stderr
    sys.stdout = sys.stderr
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    answer: tuple[str, Any]
    try:
        answer = ("ok", fn())
    except BaseException as exc:  # anything a plugin does is reported
        if isinstance(exc, passes):  # the caller's own errors, raised again in the parent
            answer = ("raise", exc)
        elif isinstance(exc, IsolatedError):  # a message that already says what failed
            answer = ("own", str(exc))
        else:
            answer = ("error", _describe(exc))
    try:
        sys.stderr.flush()
        try:
            send.send(answer)  # pickled whole before a byte is written
        except Exception as exc:  # a third-party object may fail to pickle any way
            send.send(("unpicklable", f"{type(exc).__name__}: {exc}"))
    finally:
        os._exit(0)  # no atexit handlers or buffers of the parent run twice


def _describe(exc: BaseException) -> str:
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r})"
    return f"{type(exc).__name__}: {exc}"


def call_isolated(fn: Callable[[], T], *, timeout_s: float | None, what: str,
                  passes: tuple[type[BaseException], ...] = ()) -> T:
    """``fn()`` in a forked child process, at most ``timeout_s`` seconds (None: no limit).

    Raises :class:`IsolatedError` naming ``what`` when ``fn`` raises (its own
    :class:`IsolatedError` message is kept as it is), exits, dies or takes longer; an
    exception of a type in ``passes`` (picklable) is raised again as it is.
    """
    result = call_isolated_each([(fn, what)], timeout_s=timeout_s, passes=passes)[0]
    if isinstance(result, IsolatedError):
        raise result
    return result


def call_isolated_each(calls: Sequence[tuple[Callable[[], T], str]], *,
                       timeout_s: float | None,
                       passes: tuple[type[BaseException], ...] = ()
                       ) -> list[T | IsolatedError]:
    """Each ``(fn, what)`` of ``calls`` as :func:`call_isolated` does, all at once.

    The children run side by side (the cores a run's tables wait for; a policy decides in a
    fraction of a second, its process's start is most of its cost), each within
    ``timeout_s`` of the start. Returns each call's result, or the :class:`IsolatedError` that
    says how it failed, in the order of ``calls``; an exception of a type in ``passes`` is
    raised again (the first such call's) once every child has ended.
    """
    if not _forks():
        return [_in_process(fn, what, passes) for fn, what in calls]
    ctx = multiprocessing.get_context("fork")
    sys.stdout.flush()  # what the parent printed is not the children's to print again
    sys.stderr.flush()
    started = []
    try:
        for fn, _ in calls:
            recv, send = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=_child, args=(fn, send, passes), daemon=True)
            proc.start()
            send.close()
            started.append((proc, recv))
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        answers = [_answer(proc, recv, deadline, what, timeout_s)
                   for (proc, recv), (_, what) in zip(started, calls, strict=True)]
    finally:
        for proc, recv in started:
            recv.close()
            if proc.is_alive():
                proc.kill()
            proc.join()
    for answer in answers:
        if isinstance(answer, _Raised):
            raise answer.exc
    return [a for a in answers if not isinstance(a, _Raised)]


class _Raised:
    """An exception of the caller's own (``passes``) that a child raised."""

    def __init__(self, exc: BaseException) -> None:
        self.exc = exc


def _answer(proc: Any, recv: Any, deadline: float | None, what: str,
            timeout_s: float | None) -> Any:
    """A child's result, :class:`IsolatedError` or :class:`_Raised`, by ``deadline``."""
    left = None if deadline is None else max(deadline - time.monotonic(), 0.0)
    if not recv.poll(left):
        return IsolatedError(f"{what} did not finish within {timeout_s:.0f} s (stopped)")
    try:
        kind, payload = recv.recv()
    except (EOFError, OSError):
        proc.join(5)
        return IsolatedError(f"{what} ended its process (exit code {proc.exitcode})")
    if kind == "unpicklable":
        return UnpicklableResultError(f"{what} returned what does not pickle ({payload})")
    if kind == "raise":
        return _Raised(payload)
    if kind != "ok":
        return IsolatedError(payload if kind == "own" else f"{what} {payload}")
    return payload


def _in_process(fn: Callable[[], T], what: str,
                passes: tuple[type[BaseException], ...]) -> T | IsolatedError:
    """``fn()`` here, where there is no ``fork``: guarded against exceptions only."""
    try:
        return fn()
    except (IsolatedError, KeyboardInterrupt, MemoryError):
        raise
    except BaseException as exc:
        if isinstance(exc, passes):
            raise
        return IsolatedError(f"{what} {_describe(exc)}")
