from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from ttcbench._api.host import load_plugins


@pytest.fixture(scope="session")
def host():
    return load_plugins()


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
