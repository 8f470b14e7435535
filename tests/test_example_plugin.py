"""The plugin guide's minimal plugin distribution loads through an entry point and passes the kit.

The test session installs it with pip (see ``conftest.py``), as a user would.
"""

from pathlib import Path

import ttcbench_twopoint
from ttcbench.testing import model_conformance

EXAMPLE = Path(__file__).parent / "example_plugin"


def test_the_plugin_guide_shows_the_example_verbatim():
    readme = (Path(__file__).parents[1] / "docs" / "plugins.md").read_text()
    assert (EXAMPLE / "ttcbench_twopoint.py").read_text().strip() in readme
    assert (EXAMPLE / "pyproject.toml").read_text().strip() in readme


def test_example_loads_through_an_entry_point(host):
    info = host.get("model", "twopoint")
    assert info.cls is ttcbench_twopoint.TwoPoint and info.distribution == "ttcbench-twopoint"


# two sizes a few frames apart are the whole model: at a standstill the measurement noise
# alone makes it forecast contacts, which the kit catches
test_example_conformance = model_conformance(
    ttcbench_twopoint.TwoPoint, params={"gap": 3},
    expected_failures={"not_approaching": "two-point differencing: noise forecasts contacts"})
