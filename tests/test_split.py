"""A sequence's job cut into its cells (after its worker died twice) and joined again."""

from pathlib import Path

import numpy as np
import pytest

from ttcbench._run.jobs import JobResult, jobs_of, run_job
from ttcbench._run.resolve import parse_config
from ttcbench._run.split import cells_of, joined

from .conftest import short_scene


@pytest.fixture(scope="module")
def job(host):
    config = parse_config({
        "name": "t", "segmenters": ["saturated", {"saturated": {"s_min": 150}}],
        "models": ["inverse-line", "twopoint", {"twopoint": {"gap": 3}}],
        "sequences": [{"name": "a", "synthetic": short_scene(frames=25)}]}, host)
    return jobs_of(config)[0]


def test_the_cells_jobs_cover_the_job_one_cell_each_in_config_order(job):
    cells = cells_of(job)
    assert [(c.segmenters[0].label, c.models[0].label) for c in cells] == \
        [(s.label, m.label) for s in job.segmenters for m in job.models]
    assert all(len(c.segmenters) == len(c.models) == 1 and c.plots_dir is None for c in cells)


def test_joined_cells_are_the_whole_jobs_cells(job):
    whole = run_job(job)
    parts = [run_job(c) for c in reversed(cells_of(job))]  # any order of arrival
    again = joined(job, list(reversed(parts)))
    assert list(again.cells) == list(whole.cells) and not again.failures
    for key, cell in whole.cells.items():
        for col, values in cell.data.items():
            np.testing.assert_array_equal(again.cells[key].data[col], values, err_msg=col)


def test_joined_keeps_every_failure_and_a_note_once(job):
    a, b = JobResult("a", notes=["3 frames dropped"]), JobResult("a", notes=["3 frames dropped"])
    a.seconds, b.seconds = {"segmentation": 1.0}, {"segmentation": 0.5, "models": 2.0}
    out = joined(job, [a, b])
    assert out.notes == ["3 frames dropped"] and out.seconds == {"segmentation": 1.5,
                                                                 "models": 2.0}


def test_a_stored_cells_jobs_resume_from_the_cells_an_attempt_finished(job, tmp_path: Path):
    from dataclasses import replace

    stored = replace(job, cells_dir=tmp_path)
    assert all(c.resume and c.cells_dir == tmp_path for c in cells_of(stored))
    assert not any(c.resume for c in cells_of(job))


def test_pieces_join_a_cut_job_when_its_last_cell_is_in(job):
    from ttcbench._run.split import Pieces

    pieces = Pieces([job, cells_of(job)[0]])
    assert pieces.cut(1) is None  # one cell already: nothing to cut
    cells = pieces.cut(0)
    assert cells is not None and len(cells) == 6 and pieces.cell(0, 5) == cells[5]
    results = [run_job(c) for c in cells]
    assert all(pieces.add(0, c, r) is None for c, r in enumerate(results[:-1]))
    whole = pieces.add(0, 5, results[-1])
    assert whole is not None and len(whole.cells) == 6
