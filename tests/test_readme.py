"""The README's commands, run verbatim on a fresh copy of the repository, and its size."""

from __future__ import annotations

import csv
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ttcbench._paths import data_dir

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
#: the sections whose ``sh`` blocks a new user types after `make install`
RUN_SECTIONS = ("Quick start", "Submit a plugin")


def _section(title: str) -> str:
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", README, re.S | re.M)
    assert m, f"no section '{title}' in the README"
    return m.group(1)


def _commands(title: str) -> list[list[str]]:
    out = []
    for block in re.findall(r"```sh\n(.*?)```", _section(title), re.S):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            if words:
                out.append(words)
    return out


def _fresh_copy(dest: Path) -> Path:
    """The files git tracks (what a clone has), copied to ``dest``."""
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                            check=False)
    if listed.returncode != 0:
        pytest.skip("not a git checkout: no way to tell what a fresh clone holds")
    for name in listed.stdout.decode().split("\0"):
        if name and (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, dest / name)
    return dest


def test_the_readme_is_one_screen_and_a_bit():
    words = len(re.sub(r"```.*?```", "", README, flags=re.S).split())
    assert words <= 1500, f"{words} words"
    for page in re.findall(r"\]\((docs/[^)#]+)", README):
        assert (ROOT / page).is_file(), page


def test_the_readme_commands_run_verbatim_on_a_fresh_copy(tmp_path: Path, host):
    if "color" not in host.names("segmenter"):
        pytest.skip("the README's suites need the built-in plugins (not in this environment)")
    repo = _fresh_copy(tmp_path / "repo")
    env = {**os.environ, "TTCBENCH_DATA": str(data_dir(ROOT / "configs"))}
    has_can = (Path(env["TTCBENCH_DATA"]) / "real" / "byu_can" / "gt.csv").is_file()
    # `pip install` puts the plugin in a folder of its own on the path, not in the
    # environment the other tests share
    site = tmp_path / "site"
    env.update(PIP_TARGET=str(site), PIP_NO_DEPS="1", PIP_NO_BUILD_ISOLATION="0",
               PIP_NO_INDEX="1", PYTHONPATH=os.pathsep.join(
                   p for p in (str(site), os.environ.get("PYTHONPATH", "")) if p))
    before = _tree(repo / "results")
    ran, said = 0, {}
    for title in RUN_SECTIONS:
        for words in _commands(title):
            assert Path(words[0]).name in ("ttcbench", "pip"), words
            if "configs/real.yaml" in words and not has_can:
                continue  # the real can is not on this machine: the command says so itself
            tool = ["-m", "pip"] if words[0] == "pip" else ["-m", "ttcbench"]
            res = subprocess.run([sys.executable, *tool, *words[1:]], cwd=repo,
                                 env=env, capture_output=True, text=True, timeout=900,
                                 check=False)
            assert res.returncode == 0, f"{shlex.join(words)}:\n{res.stderr[-3000:]}"
            said[words[1]] = res.stdout
            ran += 1
    assert ran >= 8
    runs = sorted(p.name.split("-")[0] for p in (repo / "runs").iterdir())
    assert runs == ["paper", "paper", "quick"], runs  # default folders, one per run
    assert _tree(repo / "results") == before  # no command wrote into the committed results
    # the submitted plugin is on the merged board, ranked among the suite's own models, and
    # compared with a built-in
    with (repo / "board" / "leaderboard.csv").open() as fh:
        rows = {(r["segmenter"], r["model"]): r for r in csv.DictReader(fh)}
    assert rows[("color", "twopoint")]["rank"] and ("color", "scalar-kalman") in rows
    assert "color / twopoint" in said["compare"]


def _tree(folder: Path) -> dict[str, tuple[int, int]]:
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file()}
