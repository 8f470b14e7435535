"""Serial, process-pool and Dask runs write byte-identical predictions."""

from pathlib import Path

import pytest

from ttcbench._run.options import ExecOptions
from ttcbench._run.resolve import parse_config
from ttcbench._run.runner import run

from .conftest import short_scene


@pytest.fixture(scope="module")
def config(host):
    return parse_config({
        "name": "t", "segmenters": ["saturated"],
        "models": ["inverse-line", "twopoint", "slow-line", {"twopoint": {"gap": 3}}],
        "sequences": [{"name": "a", "seeds": [1, 2, 3],
                       "synthetic": short_scene(frames=30, noise={"sensor_std": 3.0})}]}, host)


@pytest.fixture(scope="module")
def serial(config, tmp_path_factory) -> bytes:
    out = tmp_path_factory.mktemp("serial")
    run(config, out, ExecOptions(plots=False, use_cache=False, workers=1))
    return (out / "predictions.csv").read_bytes()


def test_process_pool_matches_serial(config, serial, tmp_path: Path):
    run(config, tmp_path, ExecOptions(plots=False, use_cache=False, workers=2))
    assert (tmp_path / "predictions.csv").read_bytes() == serial


def test_dask_local_cluster_matches_serial(config, serial, tmp_path: Path):
    pytest.importorskip("dask.distributed")
    run(config, tmp_path, ExecOptions(plots=False, use_cache=False, workers=2, executor="dask"))
    assert (tmp_path / "predictions.csv").read_bytes() == serial


def test_while_pooled_runs_once_after_the_first_pooled_job(config, tmp_path: Path):
    from ttcbench._run.executors import execute
    from ttcbench._run.jobs import jobs_of

    jobs = jobs_of(config, cells_dir=tmp_path / "cells")
    order: list[str] = []
    execute(jobs, 2, lambda res: order.append(res.sequence),
            while_pooled=lambda: order.append("pooled"))
    assert order.count("pooled") == 1 and order.index("pooled") == 1 and len(order) == 4
    order.clear()
    execute(jobs, 0, lambda res: order.append(res.sequence),
            while_pooled=lambda: order.append("pooled"))
    assert "pooled" not in order and len(order) == 3  # in this process: nothing to overlap
