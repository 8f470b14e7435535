"""A source that failed while the run was being set up, standing in for it in the run.

A third-party source may raise anything (or call ``sys.exit``) in its constructor, its
``camera`` or ``target``, or ``len()``. That is the plugin's fault, not the user's input: the
sequence's cells fail with one line naming the source, and the other sequences run, as when
the source fails later, in a job. Bad input the source reports as
:class:`~ttcbench.DataError` stays a configuration error (exit 2, before any work).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Source
from ttcbench._api.values import Camera
from ttcbench.errors import TTCBenchError

__all__ = ["BrokenSource", "SourceSetupError"]


class SourceSetupError(TTCBenchError):
    """What the broken source raises in the job; ``original`` is the setup's traceback."""

    def __init__(self, message: str, original: str) -> None:
        super().__init__(message)
        self.original = original


class BrokenSource(Source):
    """Stands for source ``source_name``, which failed while the run was set up.

    ``message`` is the line its cells fail with; ``original`` the traceback (or what is
    known of the failure) for ``errors.log``.
    """

    name: ClassVar[str] = "broken"

    def __init__(self, source_name: str, message: str, original: str = "") -> None:
        super().__init__(".")
        self.source_name = source_name
        self.message = message
        self.original = original or message + "\n"

    def _fail(self) -> SourceSetupError:
        return SourceSetupError(self.message, self.original)

    @property
    def camera(self) -> Camera:
        """Never available: raises the setup's error."""
        raise self._fail()

    def __len__(self) -> int:
        return 0

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Raises the setup's error (the job fails its cells with it)."""
        raise self._fail()

    def fingerprint(self) -> dict[str, Any]:
        """The source and the error: never the key of anything stored."""
        return {"source": self.source_name, "broken": self.message}
