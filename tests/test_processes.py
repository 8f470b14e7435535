"""The process around the plugins: time limits, dying workers, a dead parent, Ctrl-C, prints.

Real processes throughout: the hostile models of ``tests/plugins/ttcbench-fault-process``
(installed with pip) misbehave on the 25 fps sequences only.
"""

from __future__ import annotations

import contextlib
import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .conftest import default_sigint, short_scene, write_config


def _config(path: Path, models: list[str], seeds: int = 2) -> Path:
    return write_config(path, {
        "name": "procs",
        "sequences": [{"name": "good", "seeds": list(range(seeds)),
                       "synthetic": short_scene(frames=20)},
                      {"name": "bad", "synthetic": short_scene(frames=20, fps=25)}],
        "segmenters": ["saturated"], "models": models})


def _run(env, cfg: Path, out: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out", str(out),
                           "--no-plots", "--quiet", *extra], capture_output=True, text=True,
                          env=env, timeout=300, check=False)


def _board(out: Path) -> dict[str, dict[str, str]]:
    with (out / "leaderboard.csv").open() as fh:
        return {r["model"]: r for r in csv.DictReader(fh)}


def _group_alive(pgid: int) -> list[int]:
    """Pids of live (not zombie) processes in process group ``pgid``."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            out.append(int(stat.parent.name))
    return out


def _children(pid: int) -> list[int]:
    kids = []
    for task in Path(f"/proc/{pid}/task").glob("*/children"):
        with contextlib.suppress(OSError):
            kids += [int(k) for k in task.read_text().split()]
    return kids


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_hung_plugin_times_out_and_the_run_goes_on(fault_env, tmp_path, workers):
    cfg = _config(tmp_path / "c.yaml", ["inverse-line", "hangs"])
    t0 = time.monotonic()
    res = _run(fault_env, cfg, tmp_path / "out", "--workers", workers, "--cell-timeout", "2")
    assert res.returncode == 1, res.stderr
    assert time.monotonic() - t0 < 60
    board = _board(tmp_path / "out")
    assert board["inverse-line"]["status"] == "ok" and board["inverse-line"]["sequences"] == "3"
    assert "bad: model 'hangs': CellTimeout: model 'hangs' timed out after 2 s" in \
        board["hangs"]["status"]
    assert "failed on 1 of 3 sequences" in board["hangs"]["status"]


@pytest.mark.parametrize("workers", ["1", "2"])  # one worker has its watchdog too
def test_a_plugin_stuck_beyond_signals_is_stopped_by_the_pool(fault_env, tmp_path, workers):
    cfg = _config(tmp_path / "c.yaml", ["inverse-line", "hangs-hard"])
    res = _run(fault_env, cfg, tmp_path / "out", "--workers", workers, "--cell-timeout", "1")
    assert res.returncode == 1, res.stderr
    board = _board(tmp_path / "out")
    # stopped at the job's limit (1 s for each plugin and for the frames: 4 s), then at its
    # cell's (3 s) when the job runs one cell to a worker: the other model's cell is kept
    assert "timed out: the worker was stopped after 3 s on sequence 'bad'" in \
        board["hangs-hard"]["status"]
    assert board["inverse-line"]["status"] == "ok"
    with (tmp_path / "out" / "predictions.csv").open() as fh:
        done = {(r["sequence"], r["model"]) for r in csv.DictReader(fh)}
    assert ("good-s0", "hangs-hard") in done and ("good-s1", "inverse-line") in done
    assert ("bad", "inverse-line") in done and ("bad", "hangs-hard") not in done


def test_a_dying_worker_fails_only_the_cells_of_the_plugin_that_kills_it(fault_env, tmp_path):
    """Before the pool ran a twice-dead job cell by cell, the good model's cells of that
    sequence were lost with the dying model's."""
    cfg = _config(tmp_path / "c.yaml", ["inverse-line", "dies"], seeds=3)
    res = subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                          str(tmp_path / "out"), "--quiet", "--workers", "2"],
                         capture_output=True, text=True, env=fault_env, timeout=300, check=False)
    assert res.returncode == 1, res.stderr
    assert "BrokenProcessPool" not in res.stderr and "internal error" not in res.stderr
    board = _board(tmp_path / "out")
    assert "worker process died (exit code 7) on sequence 'bad', twice" in \
        board["dies"]["status"]
    assert board["inverse-line"]["status"] == "ok"
    with (tmp_path / "out" / "predictions.csv").open() as fh:
        done = {(r["sequence"], r["model"]) for r in csv.DictReader(fh)}
    assert {s for s, _ in done} == {"good-s0", "good-s1", "good-s2", "bad"}
    assert ("bad", "inverse-line") in done and ("bad", "dies") not in done
    figures = {p.name for p in (tmp_path / "out" / "plots").glob("*bad*")}
    assert figures, "the sequence cut into cells still has its figures"


def _start_busy_run(env, tmp_path: Path, model: str = "hangs") -> subprocess.Popen[str]:
    cfg = _config(tmp_path / "c.yaml", [model], seeds=1)
    # both workers busy for ever on the bad sequence's twin
    cfg.write_text(cfg.read_text().replace("fps: 30", "fps: 25"))
    return subprocess.Popen([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                             str(tmp_path / "out"), "--workers", "2", "--no-plots",
                             "--cell-timeout", "none"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, start_new_session=True,
                            preexec_fn=default_sigint)


def _wait_for_workers(proc: subprocess.Popen[str], n: int) -> list[int]:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        kids = _children(proc.pid)
        if len(kids) >= n:
            time.sleep(3)  # let them import and start their jobs
            return _children(proc.pid)
        time.sleep(0.1)
    raise AssertionError("the workers did not start")


@pytest.mark.parametrize("model", ["hangs", "holds-gil"])
def test_workers_exit_when_their_parent_is_killed(fault_env, tmp_path, model):
    # holds-gil: a C loop that never releases the GIL, so only the kernel's
    # PR_SET_PDEATHSIG (not the watcher thread) can end the worker
    proc = _start_busy_run(fault_env, tmp_path, model)
    workers = _wait_for_workers(proc, 2)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _group_alive(proc.pid):
        time.sleep(0.2)
    assert _group_alive(proc.pid) == [], f"workers {workers} outlived their parent"


def test_one_ctrl_c_stops_a_parallel_run_cleanly(fault_env, tmp_path):
    proc = _start_busy_run(fault_env, tmp_path)
    _wait_for_workers(proc, 2)
    t0 = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)  # what the terminal does: the whole group
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and time.monotonic() - t0 < 5
    assert "interrupted" in err and "Traceback" not in err and len(err.splitlines()) <= 2, err
    assert _group_alive(proc.pid) == []


def test_no_process_outlives_a_finished_parallel_run(tmp_path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "ok", "sequences": [{"name": "a", "seeds": [0, 1, 2],
                                     "synthetic": short_scene(frames=15)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    proc = subprocess.Popen([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                             str(tmp_path / "out"), "--workers", "2", "--no-plots", "--quiet"],
                            start_new_session=True)
    assert proc.wait(timeout=300) == 0
    assert _group_alive(proc.pid) == []


@pytest.mark.parametrize("workers", ["1", "2"])
def test_plugin_prints_stay_out_of_the_tables(fault_env, tmp_path, workers):
    cfg = _config(tmp_path / "c.yaml", ["inverse-line", "prints"], seeds=1)
    res = subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                          str(tmp_path / "out"), "--no-plots", "--workers", workers],
                         capture_output=True, text=True, env=fault_env, timeout=300,
                         check=False)
    assert res.returncode == 0, res.stderr
    assert "PLUGIN NOISE" not in res.stdout and "segmenter   model" in res.stdout
    assert "PLUGIN NOISE" in res.stderr


def test_a_malformed_dask_address_is_exit_2_and_writes_nothing(tmp_path):
    pytest.importorskip("distributed")
    cfg = _config(tmp_path / "c.yaml", ["inverse-line"], seeds=1)
    res = subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                          str(tmp_path / "out"), "--executor", "dask", "--dask-address",
                          "not an address"], capture_output=True, text=True, timeout=120,
                         check=False)
    assert res.returncode == 2 and "--dask-address not an address: not an address" in res.stderr
    assert not (tmp_path / "out").exists()
    alone = subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                            str(tmp_path / "out"), "--dask-address", "tcp://127.0.0.1:1"],
                           capture_output=True, text=True, timeout=120, check=False)
    assert alone.returncode == 2 and "needs '--executor dask'" in alone.stderr


@pytest.mark.parametrize(("model", "says"), [
    ("dies", "worker process died on sequence 'bad', twice (retried once on another worker)"),
    ("interrupts", "KeyboardInterrupt in the worker on sequence 'bad'")])
def test_a_dask_worker_that_dies_or_is_interrupted_fails_only_its_sequence(
        fault_env, tmp_path, model, says):
    pytest.importorskip("distributed")
    cfg = _config(tmp_path / "c.yaml", ["inverse-line", model], seeds=2)
    res = _run(fault_env, cfg, tmp_path / "out", "--workers", "2", "--executor", "dask")
    assert res.returncode == 1, res.stderr
    assert "Traceback" not in res.stderr and "distributed." not in res.stderr, res.stderr
    board = _board(tmp_path / "out")
    assert says in board[model]["status"] and "failed on 1 of 3" in board[model]["status"]
    with (tmp_path / "out" / "predictions.csv").open() as fh:
        done = {(r["sequence"], r["model"]) for r in csv.DictReader(fh)}
    assert ("good-s0", "inverse-line") in done and ("good-s1", model) in done
    if model == "dies":  # run again one cell to a task: the good model's cell is kept
        assert ("bad", "inverse-line") in done and ("bad", "dies") not in done


def test_a_result_right_behind_a_progress_message_is_not_missed(tmp_path):
    """A worker whose progress message and result reach the pipe together: the pool read
    both into its file buffer, its selector saw nothing more, and it waited for the result it
    had until the time limit stopped the worker (one run in a few, a job that fails at once)."""
    import types

    from ttcbench._run import pool as pool_mod
    from ttcbench._run.jobs import JobResult

    script = tmp_path / "worker.py"
    script.write_text(
        "import os, sys\n"
        "from ttcbench._run.jobs import JobResult\n"
        "from ttcbench._run.pool import _HEADER, read_message\n"
        "import pickle\n"
        "def frame(obj):\n"
        "    data = pickle.dumps(obj)\n"
        "    return _HEADER.pack(len(data)) + data\n"
        "i, job = read_message(sys.stdin.buffer)\n"
        "os.write(1, frame(('frames', 3)) + frame(('done', JobResult(job.sequence))))\n"
        "sys.stdin.buffer.read()\n")

    class OneShotPool(pool_mod.WorkerPool):
        def _spawn(self):
            proc = subprocess.Popen([sys.executable, str(script)], stdin=subprocess.PIPE,
                                    stdout=subprocess.PIPE)
            worker = pool_mod._Worker(proc)
            self.workers.append(worker)
            return worker

    job = types.SimpleNamespace(sequence="s", cell_timeout_s=20.0, segmenters=[], models=[])
    start = time.monotonic()
    with OneShotPool(1) as pool:
        results = pool.run([job])
    assert isinstance(results[0], JobResult) and not results[0].failures
    assert time.monotonic() - start < 10
