"""Shared fixtures. The core's tests run on the reference plugins of ``tests/plugins`` and the
README's example plugin, installed with pip into a site folder of the session, never on the
built-in distributions (which have their own tests)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import yaml

from ttcbench._api.host import load_plugins

HERE = Path(__file__).parent
#: the installable test distributions every core test sees
REFERENCE_DISTS = (HERE / "example_plugin", HERE / "plugins" / "ttcbench-reference")
#: deliberately broken distributions, installed only by the tests that use them
FAULT_DISTS = tuple(sorted(p for p in (HERE / "plugins").glob("ttcbench-fault-*")))


def install(dists: tuple[Path, ...], site: Path) -> Path:
    """Install distributions with pip into ``site`` (copies, so the tree stays clean)."""
    src = Path(tempfile.mkdtemp(prefix="ttcbench-dists-"))
    copies = [shutil.copytree(d, src / d.name) for d in dists]
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-build-isolation", "--target", str(site), *map(str, copies)],
                   check=True, capture_output=True, timeout=300)
    shutil.rmtree(src, ignore_errors=True)
    return site


def _use_site(site: str) -> None:
    sys.path.insert(0, site)
    os.environ["PYTHONPATH"] = os.pathsep.join(
        p for p in (site, os.environ.get("PYTHONPATH", "")) if p)


def pytest_configure(config: pytest.Config) -> None:
    """Install the reference plugins before collection; subprocesses see them too.

    Under pytest-xdist the controller installs them once and hands the folder to each worker
    (:func:`pytest_configure_node`).
    """
    worker = getattr(config, "workerinput", None)
    if worker is not None:
        _use_site(worker["ttcbench_site"])
        return
    site = install(REFERENCE_DISTS, Path(tempfile.mkdtemp(prefix="ttcbench-site-")))
    config.stash[_SITE] = str(site)
    _use_site(str(site))


_SITE = pytest.StashKey[str]()


@pytest.hookimpl(optionalhook=True)  # an xdist hook: unknown where xdist is not installed
def pytest_configure_node(node) -> None:
    """Give an xdist worker the folder of the reference plugins."""
    node.workerinput["ttcbench_site"] = node.config.stash[_SITE]


@pytest.fixture(scope="session")
def fault_env(tmp_path_factory):
    """The broken plugin distributions, installed with pip into their own site folder."""
    site = install(FAULT_DISTS, tmp_path_factory.mktemp("site"))
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", "")])
    return env


@pytest.fixture(scope="session")
def host():
    return load_plugins()


def default_sigint() -> None:
    """``preexec_fn`` of a child that a test interrupts: SIGINT back to its default.

    A shell starts a background job (``make test &``) with SIGINT ignored, and Python then
    installs no KeyboardInterrupt handler in the children: the test's Ctrl-C would be lost.
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run ``python -m ttcbench ARGS`` and capture its output."""
    return subprocess.run([sys.executable, "-m", "ttcbench", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=600, check=False)


def write_config(path: Path, data: dict) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def short_scene(**overrides) -> dict:
    """A short, noiseless constant-speed scene (fast to render)."""
    scene = {"frames": 40, "width": 320, "height": 240, "focal_px": 250,
             "obstacle": {"shape": "cylinder", "color": "red", "distance_m": 1.2},
             "motion": {"speed_mps": 0.6}}
    scene.update(overrides)
    return scene
