"""The distributions as published: wheels of the core and every plugin in a fresh venv."""

from __future__ import annotations

import re
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DISTS = [ROOT, *sorted(p.parent for p in (ROOT / "plugins").glob("*/pyproject.toml"))]


def _run(*cmd: str | Path, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, cwd=cwd,
                          timeout=900, check=False)


@pytest.fixture(scope="module")
def wheels(tmp_path_factory) -> Path:
    pytest.importorskip("setuptools")
    out = tmp_path_factory.mktemp("wheels")
    for dist in DISTS:
        res = _run(sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                   "--no-build-isolation", "--wheel-dir", out, dist)
        assert res.returncode == 0, f"{dist}: {res.stderr[-2000:]}"
    return out


def test_every_distribution_builds_a_wheel_named_for_it(wheels: Path):
    names = sorted(re.sub(r"-0\.[0-9.]+-py3-none-any\.whl$", "", p.name)
                   for p in wheels.glob("*.whl"))
    assert names == sorted(["robot_ttcbench", *(f"robot_ttcbench_{p.name.split('-', 1)[1]}"
                                                for p in DISTS[1:])])


def test_the_wheels_install_into_a_fresh_venv_and_register(wheels: Path, tmp_path: Path):
    env = tmp_path / "venv"
    venv.create(env, with_pip=True)
    py = env / "bin" / "python"
    res = _run(py, "-m", "pip", "install", "--quiet", *sorted(wheels.glob("*.whl")))
    if res.returncode != 0:
        ours = "robot-ttcbench" in res.stderr or "robot_ttcbench" in res.stderr
        if not ours and ("No matching distribution" in res.stderr
                         or "Could not fetch" in res.stderr or "connection" in res.stderr):
            pytest.skip(f"no package index for the dependencies: {res.stderr[-300:]}")
        pytest.fail(res.stderr[-3000:])
    plugins = _run(env / "bin" / "ttcbench", "plugins", cwd=tmp_path)
    assert plugins.returncode == 0, plugins.stderr
    for kind in ("Segmenters:", "Size models:", "Sources:", "Policies:"):
        assert kind in plugins.stdout
    for name, dist in (("color", "robot-ttcbench-segmenters"), ("imm", "robot-ttcbench-kalman"),
                       ("arima", "robot-ttcbench-arima"), ("sysid", "robot-ttcbench-sysid"),
                       ("kitti", "robot-ttcbench-recorded"),
                       ("probabilistic", "robot-ttcbench-policies"),
                       ("synthetic", "robot-ttcbench")):
        assert re.search(rf"^  {name} +{dist} 0\.", plugins.stdout, re.M), plugins.stdout
    assert "Load failures" not in plugins.stdout
    # the installed package, not this checkout: the templates and registry are in the wheel
    where = _run(py, "-c", "import ttcbench, importlib.resources as r; print(ttcbench.__file__);"
                 "print(r.files('ttcbench._report').joinpath('templates/report.html.j2')"
                 ".is_file(), r.files('ttcbench._data').joinpath('registry.yaml').is_file())",
                 cwd=tmp_path)
    assert str(env) in where.stdout and "True True" in where.stdout, where.stderr
    # the shipped suites travel with the wheel: run one by name, away from any checkout
    listed = _run(env / "bin" / "ttcbench", "suites", cwd=tmp_path)
    assert listed.returncode == 0 and re.search(r"^  quick +The quick start", listed.stdout,
                                                re.M), listed.stdout + listed.stderr
    quick = _run(env / "bin" / "ttcbench", "run", "quick", "--no-plots", "--quiet",
                 "--set", "sequences.red-cylinder.synthetic.frames=30", cwd=tmp_path)
    assert quick.returncode == 0, quick.stderr
    assert len(list((tmp_path / "runs").glob("quick-*/leaderboard.csv"))) == 1
