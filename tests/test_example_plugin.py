"""The README's minimal plugin distribution loads through an entry point and passes the kit."""

import sys
from importlib import metadata
from pathlib import Path

import pytest

from ttcbench._api.host import load_plugins
from ttcbench.testing import size_model_checks

EXAMPLE = Path(__file__).parent / "example_plugin"


@pytest.fixture(scope="module")
def twopoint():
    sys.path.insert(0, str(EXAMPLE))
    try:
        import ttcbench_twopoint

        yield ttcbench_twopoint
    finally:
        sys.path.remove(str(EXAMPLE))


def test_readme_shows_the_example_verbatim(twopoint):
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    assert (EXAMPLE / "ttcbench_twopoint.py").read_text().strip() in readme
    assert (EXAMPLE / "pyproject.toml").read_text().strip() in readme


def test_example_loads_through_an_entry_point(twopoint):
    ep = metadata.EntryPoint(name="twopoint", value="ttcbench_twopoint", group="ttcbench")
    host = load_plugins(strict=True, entry_points=[*metadata.entry_points(group="ttcbench"), ep])
    assert host.get("model", "twopoint").cls is twopoint.TwoPoint


@pytest.mark.parametrize("index", range(8))
def test_example_passes_the_conformance_kit(twopoint, index):
    checks = size_model_checks(twopoint.TwoPoint, params={"gap": 3}, registered=False)
    checks[index]()
