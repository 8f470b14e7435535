"""Every committed config resolves against the built-in plugins."""

from pathlib import Path

import pytest

from ttcbench._run.resolve import load_config

pytest.importorskip("ttcbench_segmenters", reason="needs the built-in plugin distributions")
CONFIGS = sorted((Path(__file__).parents[2] / "configs").glob("*.yaml"))


@pytest.mark.parametrize("path", CONFIGS, ids=[p.stem for p in CONFIGS])
def test_config_resolves(host, path: Path):
    text = path.read_text()
    if "${TTCBENCH_DATA}" in text and not load_ok(path):
        pytest.skip("needs the shared data folder")
    if "${TTCBENCH_DATA_CACHE}" in text:
        pytest.skip("needs fetched datasets (ttcbench-recorded's tests resolve it on "
                    "generated drives)")
    config = load_config(path, host)
    assert config.sequences and config.segmenters and config.models


def load_ok(path: Path) -> bool:
    from ttcbench._paths import data_dir

    return (data_dir() / "real").is_dir()
