"""Calls in child processes of their own: results, failures and time limits, side by side."""

import os
import sys
import time
from pathlib import Path

import pytest

from ttcbench._process.isolated import IsolatedError, call_isolated, call_isolated_each

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forks on Linux")


def _wait_for(path: Path, limit_s: float = 20.0) -> str:
    deadline = time.monotonic() + limit_s
    while not path.exists():
        if time.monotonic() > deadline:
            return "alone"
        time.sleep(0.01)
    return "together"


def _touch(path: Path) -> str:
    path.write_text("x")
    return "touched"


def test_the_calls_run_side_by_side_and_answer_in_order(tmp_path: Path):
    # the first call waits for a file that only the second writes: run one after the other,
    # the first would give up ("alone") before the second began
    flag = tmp_path / "flag"
    out = call_isolated_each([(lambda: _wait_for(flag), "waiter"),
                              (lambda: _touch(flag), "toucher")], timeout_s=60)
    assert out == ["together", "touched"]


def test_each_failure_is_its_own_and_named(tmp_path: Path):
    def boom() -> None:
        raise RuntimeError("no")

    def hang() -> None:
        time.sleep(60)

    out = call_isolated_each([(boom, "policy 'a'"), (lambda: os._exit(3), "policy 'b'"),
                              (hang, "policy 'c'"), (lambda: 42, "policy 'd'")], timeout_s=2)
    assert isinstance(out[0], IsolatedError) and str(out[0]) == "policy 'a' RuntimeError: no"
    assert isinstance(out[1], IsolatedError) and "exit code 3" in str(out[1])
    assert str(out[2]) == "policy 'c' did not finish within 2 s (stopped)"
    assert out[3] == 42


def test_an_error_of_the_callers_own_is_raised_again_after_all_ended(tmp_path: Path):
    done = tmp_path / "done"

    def bad() -> None:
        raise KeyError("mine")

    with pytest.raises(KeyError, match="mine"):
        call_isolated_each([(bad, "a"), (lambda: _touch(done), "b")], timeout_s=30,
                           passes=(KeyError,))
    assert done.exists()  # the other call was not cut short
    with pytest.raises(IsolatedError, match="x ValueError"):
        call_isolated(lambda: int("z"), timeout_s=30, what="x")
