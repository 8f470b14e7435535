"""Hostile input and plugin faults through the command line: every plugin kind, every command.

Each case is one ``ttcbench`` command on a small prepared world (plugins of every kind that
fail where told to, from ``tests/plugins/ttcbench-fault-kinds``; damaged files; finished
runs). Every case is checked for what the command line promises whatever the input:

- the exit code of its kind: 0 done, 1 some cells or policies failed (the rest complete),
  2 bad input (one line, nothing written);
- stderr says what the case expects, with no ``internal error``, no traceback and no line
  over 400 characters;
- stdout holds only the command's own output (a plugin's prints go to stderr).

``python -m tests.test_hostile`` prints the cases as a table (kind, case, exit code, first
line of stderr) for a tree, so two trees can be compared.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

#: a line a plugin of ttcbench-fault-kinds prints when it is imported
PLUGIN_PRINT = "a line printed at import"


@dataclass(frozen=True)
class Case:
    """One command; ``{w}`` in its arguments is the world's folder."""

    kind: str
    name: str
    args: tuple[str, ...]
    exit: int
    says: str = ""
    absent: str = ""  # a path under the world that must not exist afterwards
    logged: tuple[str, str] = ()  # (a file under the world, a text it must hold afterwards)
    stdout_closed: bool = False


def _suite(name: str, bad: dict | None = None, *, policies=(), models=("fault-model",),
           segmenters=("fault-segmenter",)) -> dict:
    seqs = [{"name": "good", "fault-source": {}}]
    seqs.append({"name": "bad", "fault-source": bad or {}})
    return {"name": name, "sequences": seqs, "segmenters": list(segmenters),
            "models": list(models), "policies": list(policies),
            "metrics": {"rank_by": "rte_median", "bootstrap_resamples": 100}}


def _run(config: str, *extra: str, out: str | None = None) -> tuple[str, ...]:
    return ("run", f"{{w}}/{config}.yaml", "--out", out or f"{{w}}/out/{config}", "--quiet",
            "--no-plots", *extra)


#: (where the source fails, how, --workers)
SOURCE_FAULTS = [("init", "raise", "0"), ("init", "exit", "2"), ("init", "os-exit", "0"),
                 ("camera", "os-exit", "2"), ("camera", "raise", "2"),
                 ("target", "exit", "0"), ("frames", "raise", "2"), ("frames", "os-exit", "2"),
                 ("ground_truth", "raise", "0"), ("ground_truth", "exit", "2"),
                 ("notes", "raise", "2")]
#: (where the policy fails, how)
POLICY_FAULTS = [("init", "raise"), ("init", "exit"), ("reset", "exit"), ("decide", "raise"),
                 ("decide", "os-exit")]

SOURCE = [Case("source", f"{at} {how}, {w} workers", _run(f"src-{at}-{how}", "--workers", w,
                                                          out=f"{{w}}/out/src-{at}-{how}-{w}"),
               1, "1 cell(s) failed: bad/")
          for at, how, w in SOURCE_FAULTS]
#: (where a source hangs) with --workers 0: the limit held only in a pool's worker before
SOURCE_HANGS = ("frames", "ground_truth")
SOURCE += [Case("source", f"{at} hang, 0 workers, --cell-timeout 3",
                _run(f"src-{at}-hang", "--workers", "0", "--cell-timeout", "3"), 1,
                "1 cell(s) failed: bad/",
                logged=(f"out/src-{at}-hang/errors.log", "timed out after 3 s"))
           for at in SOURCE_HANGS]
# in this process an os._exit ended the run silently (exit 7, no table): now its cells fail
SOURCE += [Case("source", "frames os-exit, 0 workers, says what happened",
                _run("src-frames-os-exit", "--workers", "0", out="{w}/out/src-osexit-0"), 1,
                "1 cell(s) failed: bad/",
                logged=("out/src-osexit-0/errors.log", "called os._exit(7)"))]
SOURCE += [Case("source", "fingerprint raise, --resume (asked in the parent)",
                _run("src-fingerprint-raise", "--resume"), 1, "1 cell(s) failed: bad/")]
SOURCE += [Case("source", f"{truth} ground truth found in a job, 2 workers",
                _run(f"truth-{truth}", "--workers", "2"), 1, "1 cell(s) failed: bad/")
           for truth in ("negative", "short")]
SOURCE += [Case("source", "a video that is not one", _run("video"), 2, "cannot open",
                absent="out/video"),
           Case("source", "a rate of 1e-300 frames/s", _run("tiny-fps"), 2,
                "'fps' must be in [0.001, 1e+06]", absent="out/tiny-fps"),
           Case("source", "a scene 1e300 m away", _run("far"), 2,
                "'obstacle.distance_m' must be <= 10000", absent="out/far")]

POLICY = [Case("policy", f"{how} in {at}", _run(f"pol-{at}-{how}"), 1,
               "1 policy(ies) failed")
          for at, how in POLICY_FAULTS]

# two cells, the faulty plugin's on each sequence: the good plugin's cells are kept (an os._exit
# in a worker lost them with the faulty ones before a twice-dead job ran cell by cell)
PLUGIN = [Case(kind, f"{how} in its constructor", _run(f"{kind}-{how}"), 1, "2 cell(s) failed")
          for kind in ("segmenter", "model") for how in ("raise", "exit", "os-exit")]
PLUGIN += [Case(kind, "os-exit in its constructor, 0 workers",
                _run(f"{kind}-os-exit", "--workers", "0", out=f"{{w}}/out/{kind}-osexit-0"), 1,
                "2 cell(s) failed",
                logged=(f"out/{kind}-osexit-0/errors.log", "called os._exit(7)"))
           for kind in ("segmenter", "model")]
PLUGIN += [Case("plugin", "prints at import (stdout stays the table's)",
                ("plugins",), 0, PLUGIN_PRINT)]

RUN = [Case("run", "--cell-timeout 1e308", _run("good", "--cell-timeout", "1e308"), 2,
            "at most 86400 seconds", absent="out/good"),
       Case("run", "--workers -1", _run("good", "--workers", "-1"), 2, "--workers",
            absent="out/good"),
       Case("run", "--set without a value", _run("good", "--set", "metrics"), 2,
            "expected KEY.PATH=VALUE", absent="out/good"),
       Case("run", "--sequences matching none", _run("good", "--sequences", "nope"), 2,
            "matches none of: good, bad", absent="out/good"),
       Case("run", "--resume without --out", ("run", "{w}/good.yaml", "--resume"), 2,
            "--resume needs --out"),
       Case("run", "--out is a file", _run("good", out="{w}/a-file"), 2, "not a directory"),
       # both failed after every cell had run (IsADirectoryError; the source blamed)
       Case("run", "a folder named predictions.csv in --out",
            _run("good", out="{w}/occupied/dir"), 2, "'predictions.csv' is not a regular file",
            absent="occupied/dir/cells"),
       Case("run", "a file named cells in --out", _run("good", out="{w}/occupied/file"), 2,
            "'cells' is not a folder", absent="occupied/file/cache"),
       Case("run", "a config that is an alias bomb", _run("bomb"), 2, "alias",
            absent="out/bomb"),
       Case("run", "a config in binary", _run("binary"), 2, "UTF-8", absent="out/binary"),
       Case("run", "stdout closed", _run("good", out="{w}/out/closed"), 0, "",
            stdout_closed=True)]

REPORT = [Case("report", "a folder without predictions", ("report", "{w}/empty"), 2,
               "no predictions.parquet or predictions.csv"),
          Case("report", "damaged predictions.csv", ("report", "{w}/runs/damaged"), 2,
               "predictions.csv"),
          Case("report", "damaged predictions.parquet", ("report", "{w}/runs/damaged-pq"), 2,
               "not a readable Parquet file"),
          Case("report", "a pair that failed on one sequence stays failed",
               ("report", "{w}/runs/lost"), 0, "")]

BOARD = [Case("leaderboard", "into a folder holding a run",
              ("leaderboard", "{w}/runs/a", "{w}/runs/lost", "--out", "{w}/runs/damaged"), 2,
              "holds a run"),
         Case("leaderboard", "a run.json with a malformed sequences entry",
              ("leaderboard", "{w}/runs/a", "{w}/runs/malformed", "--out", "{w}/out/board"),
              2, "run.json", absent="out/board")]

COMPARE = [Case("compare", "B's pair lost a sequence, --fail-on-regression",
                ("compare", "{w}/runs/a", "{w}/runs/lost", "--fail-on-regression",
                 "rte_median"), 1, "regressed on rte_median: 1 pair(s)"),
           Case("compare", "a gate on a metric compare does not compute",
                ("compare", "{w}/runs/a", "{w}/runs/a", "--fail-on-regression", "us_per_frame"),
                2, "not among the compared metrics"),
           Case("compare", "an unknown metric to fail on",
                ("compare", "{w}/runs/a", "{w}/runs/a", "--fail-on-regression", "rte_medain"),
                2, "did you mean 'rte_median'")]

DATA = [Case("data", "a binary registry", ("data", "list", "--registry", "{w}/binary.yaml"), 2,
             "binary.yaml"),
        Case("data", "a registry that is a device (read for ever before)",
             ("data", "list", "--registry", "/dev/zero"), 2, "is not a regular file"),
        Case("data", "a registry alias bomb", ("data", "list", "--registry", "{w}/bomb.yaml"),
             2, "alias"),
        Case("data", "a registry path out of the cache",
             ("data", "list", "--registry", "{w}/escape.yaml"), 2, "'..'"),
        Case("data", "a cache path that is a file",
             ("data", "fetch", "kitti-2011_09_26_drive_0001", "--cache-dir", "{w}/a-file"), 2,
             "a-file"),
        Case("data", "prepare --param with bad YAML",
             ("data", "prepare", "video", "{w}/bad.mp4", "--out", "{w}/out/prep",
              "--param", "focal_px=[1"), 2, "--param", absent="out/prep"),
        Case("data", "prepare --param with a Python tag",
             ("data", "prepare", "video", "{w}/bad.mp4", "--out", "{w}/out/prep",
              "--param", "focal_px=!!python/object/apply:os.getcwd []"), 2, "--param",
             absent="out/prep"),
        Case("data", "an unknown dataset", ("data", "fetch", "no-such-set"), 2,
             "no-such-set")]

OTHER = [Case("recommend", "a folder that holds no run", ("recommend", "{w}/empty"), 2,
              "not a finished run"),
         Case("synth", "an unknown scene", ("synth", "no-such-scene", "--out", "{w}/out/syn"),
              2, "no-such-scene", absent="out/syn")]

BENCH = [Case("bench", "--frames 0", ("bench", "--frames", "0", "--out", "{w}/out/bench"), 2,
              "--frames", absent="out/bench"),
         Case("bench", "a config that does not exist",
              ("bench", "--config", "{w}/nowhere.yaml", "--out", "{w}/out/bench"), 2,
              "nowhere.yaml", absent="out/bench")]

CASES = SOURCE + POLICY + PLUGIN + RUN + REPORT + BOARD + COMPARE + DATA + BENCH + OTHER


def build_world(w: Path, env: dict[str, str]) -> None:
    """Write every config and file the cases read, and the finished runs they compare."""
    def config(name: str, doc: dict) -> None:
        (w / f"{name}.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))

    for at, how, _ in SOURCE_FAULTS:
        config(f"src-{at}-{how}", _suite("s", {"fault": how, "at": at}))
    for at in SOURCE_HANGS:
        config(f"src-{at}-hang", _suite("s", {"fault": "hang", "at": at}))
    config("src-fingerprint-raise", _suite("s", {"fault": "raise", "at": "fingerprint"}))
    for truth in ("negative", "short"):
        config(f"truth-{truth}", _suite("t", {"truth": truth}))
    for at, how in POLICY_FAULTS:
        config(f"pol-{at}-{how}", _suite("p", policies=["fault-policy", {"fault-policy": {
            "fault": how, "at": at}}]))
    for how in ("raise", "exit", "os-exit"):
        config(f"segmenter-{how}", _suite("g", segmenters=["fault-segmenter", {
            "fault-segmenter": {"fault": how}}]))
        config(f"model-{how}", _suite("m", models=["fault-model", {"fault-model": {
            "fault": how}}]))
    config("good", _suite("g"))
    (w / "bad.mp4").write_bytes(bytes(range(256)) * 80)
    config("video", {**_suite("v"), "sequences": [
        {"name": "v", "video": {"path": "bad.mp4", "focal_px": 500}}]})
    config("tiny-fps", {**_suite("f"), "sequences": [
        {"name": "f", "synthetic": {"frames": 10, "fps": 1e-300}}]})
    config("far", {**_suite("f"), "sequences": [
        {"name": "f", "synthetic": {"frames": 10, "obstacle": {"distance_m": 1e300}}}]})
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n"
        for p, c in zip("abcdefg", "bcdefgh", strict=True))
    (w / "bomb.yaml").write_text(bomb)
    (w / "binary.yaml").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe" + bytes(range(256)))
    (w / "escape.yaml").write_text(yaml.safe_dump({"evil": {"path": "../../etc", "files": [
        {"url": "https://example.invalid/x.zip"}]}}))
    (w / "a-file").write_text("not a folder")
    (w / "occupied" / "dir" / "predictions.csv").mkdir(parents=True)
    (w / "occupied" / "file").mkdir()
    (w / "occupied" / "file" / "cells").write_text("not a folder")
    (w / "empty").mkdir()
    runs = w / "runs"
    config("suite-a", _suite("suite"))
    config("suite-lost", _suite("suite", {"fault": "raise", "at": "frames"}))
    for name, cfg in (("a", "suite-a"), ("lost", "suite-lost")):
        subprocess.run([sys.executable, "-m", "ttcbench", "run", str(w / f"{cfg}.yaml"),
                        "--out", str(runs / name), "--quiet", "--no-plots"],
                       env=env, capture_output=True, text=True, timeout=300, check=False)
    shutil.copytree(runs / "a", runs / "damaged")
    preds = runs / "damaged" / "predictions.csv"
    preds.write_text(preds.read_text()[:200] + "\n1,2,three\n")
    (runs / "damaged" / "predictions.parquet").unlink()  # the CSV is what is read then
    shutil.copytree(runs / "a", runs / "damaged-pq")
    pq = runs / "damaged-pq" / "predictions.parquet"
    pq.write_bytes(pq.read_bytes()[:300])
    shutil.copytree(runs / "a", runs / "malformed")
    record = json.loads((runs / "malformed" / "run.json").read_text())
    record["sequences"] = [{"nome": "good"}, 7]
    (runs / "malformed" / "run.json").write_text(json.dumps(record))


def run_case(case: Case, w: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """Run one case's command in the world ``w``."""
    cmd = [sys.executable, "-m", "ttcbench", *(a.replace("{w}", str(w)) for a in case.args)]
    if case.stdout_closed:  # the shell's `>&-`: the command starts without a stdout
        cmd = ["sh", "-c", 'exec "$@" >&-', "sh", *cmd]
    return subprocess.run(cmd, env={**env, "TTCBENCH_DATA_CACHE": str(w / "cache"),
                                    "COLUMNS": "100", "TTCBENCH_FAULT_KINDS_PRINT": "1"},
                          capture_output=True, text=True, timeout=300, check=False, cwd=w)


@pytest.fixture(scope="module")
def world(tmp_path_factory, fault_env):
    w = tmp_path_factory.mktemp("hostile")
    build_world(w, fault_env)
    return w, fault_env


@pytest.mark.parametrize("case", CASES, ids=[f"{c.kind}: {c.name}" for c in CASES])
def test_a_hostile_case_gets_the_answer_of_its_kind(world, case: Case):
    w, env = world
    res = run_case(case, w, env)
    err = res.stderr
    assert "internal error" not in err and "Traceback" not in err, err
    assert res.returncode == case.exit, err
    assert case.says in err, err
    assert all(len(line) <= 400 for line in err.splitlines()), err
    assert PLUGIN_PRINT not in (res.stdout or "")
    if case.exit == 2:
        errors = [line for line in err.splitlines() if "error:" in line]  # argparse's too
        assert len(errors) == 1, err
    if case.absent:
        assert not (w / case.absent).exists()
    if case.logged:
        assert case.logged[1] in (w / case.logged[0]).read_text()


def test_a_pair_that_lost_a_sequence_is_never_rebuilt_as_ok(world):
    w, env = world
    run_case(Case("report", "", ("report", "{w}/runs/lost"), 0), w, env)
    rows = (w / "runs" / "lost" / "leaderboard.csv").read_text()
    assert "failed on 1 of 2 sequences" in rows


def _table(root: Path) -> str:
    """The cases as a Markdown table, run in ``root`` (the world is built there)."""
    env = dict(os.environ)
    here = Path(__file__).parent
    from tests.conftest import FAULT_DISTS, REFERENCE_DISTS, install

    site = install(REFERENCE_DISTS + FAULT_DISTS, root / "site")
    env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", ""), str(here.parent)])
    build_world(root, env)
    lines = ["| kind | case | exit | stderr (first line) |", "|---|---|---|---|"]
    for case in CASES:
        res = run_case(case, root, env)
        said = [x for x in res.stderr.replace(str(root), "W").splitlines()
                if x.strip() and PLUGIN_PRINT not in x]
        first = next((x for x in said if "error" in x), said[0] if said else "")
        first = first.replace("|", "\\|")[:160]
        lines.append(f"| {case.kind} | {case.name} | {res.returncode} | {first} |")
    return "\n".join(lines)


if __name__ == "__main__":
    import tempfile

    print(_table(Path(tempfile.mkdtemp(prefix="ttcbench-hostile-"))))
