"""A sequence's frames decoded once for a whole tune, then read from a memory map.

A trial of a segmenter reads every dev frame again, and producing a frame (rendering a scene,
decoding a PNG or a video) can cost more than segmenting it. :class:`StoredFrames` stands in
for a source: on the first pass it writes the frames it yields into one ``.npy`` file (with a
mask of the frames the source could not read), and every later pass reads them from a memory
map. Everything else (camera, target, ground truth, fingerprint) is the source's own, so
measurement caches and cell keys are unchanged. A sequence whose frames change size is not
stored (it is read from the source every time).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Source
from ttcbench._run.wrapper import SourceWrapper

__all__ = ["StoredFrames"]


class StoredFrames(SourceWrapper):
    """``source``, whose frames are kept in ``path`` (``.npy``) after the first pass."""

    def __init__(self, source: Source, path: Path) -> None:
        super().__init__(source)
        self.path = path

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """The frames, from the store once it holds them."""
        mask = self.path.with_suffix(".mask.npy")
        if self.path.is_file() and mask.is_file():
            data = np.load(self.path, mmap_mode="r")
            ok = np.load(mask)
            for k in range(len(ok)):
                yield np.array(data[k]) if ok[k] else None
            return
        yield from self._store()

    def _store(self) -> Iterator[NDArray[np.uint8] | None]:
        """Yield the source's frames, storing them; a change of size stops the storing.

        The store is written when the last of ``len(source)`` frames is read, before it is
        yielded: a reader takes exactly that many frames and never asks the generator for its
        end (which is where a write after the loop would wait for ever).
        """
        frames: list[NDArray[np.uint8] | None] = []
        shape: tuple[int, ...] | None = None
        keep, n = True, len(self.inner)
        for frame in self.inner.frames():
            if keep and frame is not None:
                shape = shape or frame.shape
                keep = frame.shape == shape and frame.dtype == np.uint8
            if keep:
                frames.append(frame)
                if len(frames) == n and shape is not None:
                    self._write(frames, shape)
                    keep = False  # written: what follows (a source past its length) is not
            yield frame
        if keep and shape is not None:  # the source ended before its length
            self._write(frames, shape)

    def _write(self, frames: list[NDArray[np.uint8] | None], shape: tuple[int, ...]) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.partial")
        try:
            out = np.lib.format.open_memmap(tmp, mode="w+", dtype=np.uint8,
                                            shape=(len(frames), *shape))
            for k, frame in enumerate(frames):
                if frame is not None:
                    out[k] = frame
            out.flush()
            del out
            np.save(self.path.with_suffix(".mask.npy"),
                    np.array([f is not None for f in frames]))
            os.replace(tmp, self.path)
        except OSError:  # a full disk: the frames are read from the source next time
            with contextlib.suppress(OSError):
                tmp.unlink()
