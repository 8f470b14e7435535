"""The tune's frame store: written on the first pass, read from it on every later one."""

from __future__ import annotations

import numpy as np

from ttcbench._run.pipeline import segment_sequence
from ttcbench._sources.synthetic import SyntheticSource
from ttcbench._tune.frames import StoredFrames

from .conftest import short_scene


class _Counting(SyntheticSource):
    """A synthetic source that counts the frames it renders."""

    rendered = 0

    def frames(self):
        for frame in super().frames():
            type(self).rendered += 1
            yield frame


def test_a_reader_of_len_frames_fills_the_store_and_the_next_pass_renders_nothing(tmp_path):
    src = _Counting(**short_scene(frames=12))
    store = StoredFrames(src, tmp_path / "frames" / "s.npy")
    first = list(zip(range(len(store)), store.frames(), strict=False))  # as the runner reads
    assert _Counting.rendered == 12 and store.path.is_file()
    again = [f for _, f in zip(range(len(store)), store.frames(), strict=False)]
    assert _Counting.rendered == 12  # from the memory map
    for (_, a), b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)


def test_the_runner_s_measurement_pass_leaves_a_store_behind(tmp_path, host):
    src = _Counting(**short_scene(frames=10))
    store = StoredFrames(src, tmp_path / "s.npy")
    seg = host.get("segmenter", "saturated").cls()
    segment_sequence(store, [seg])
    assert store.path.is_file() and store.path.with_suffix(".mask.npy").is_file()
    before = _Counting.rendered
    segment_sequence(store, [seg])
    assert _Counting.rendered == before
