"""``os._exit`` in a plugin that runs in ttcbench's own process, made a failure of its cells.

With ``--workers 0`` the plugins run in the process that writes the tables: a plugin that
calls ``os._exit`` would end the run there and then, silently, with no table written (a pool
worker's death is seen and reported by the pool instead). While :func:`exits_fail` is active,
``os._exit`` raises :class:`PluginExit` in this process, so the plugin's cells fail with one
line saying what it did; in a child forked meanwhile it is the real ``os._exit``.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from typing import NoReturn

__all__ = ["PluginExit", "exits_fail"]


class PluginExit(BaseException):
    """A plugin called ``os._exit`` in ttcbench's own process.

    A BaseException, so that a plugin's ``except Exception`` cannot swallow it.
    """


@contextlib.contextmanager
def exits_fail() -> Iterator[None]:
    """Within the block, ``os._exit`` in this process raises :class:`PluginExit`."""
    real, pid = os._exit, os.getpid()

    def _exit(code: int) -> NoReturn:
        if os.getpid() != pid:  # a child forked by the plugin, or by an isolated call
            real(code)
        raise PluginExit(f"called os._exit({code}), which would have ended the run (with "
                         "--workers 0 plugins run in ttcbench's own process)")

    setattr(os, "_exit", _exit)  # noqa: B010  (mypy: a module attribute replaced on purpose)
    try:
        yield
    finally:
        setattr(os, "_exit", real)  # noqa: B010
