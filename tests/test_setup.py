"""The run's set-up in child processes: each source (constructor, target, camera, len()) and
each segmenter's check against the sequences' targets."""

from __future__ import annotations

import sys
import threading
import time
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from ttcbench import DataError, ParamError, Segmenter, Target
from ttcbench._run.broken import BrokenSource, SourceSetupError
from ttcbench._run.resolve import PluginSpec
from ttcbench._run.source_setup import SETUP_TIMEOUT_S, built_source, setup_timeout
from ttcbench.errors import ConfigError

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="the child process is forked (Linux)")


sys.path.insert(0, str(Path(__file__).parent / "plugins" / "ttcbench-fault-kinds"))
from ttcbench_fault_kinds import FaultSource  # noqa: E402  (the fault distribution's source)


class _Source(FaultSource):
    """The fault-kinds source (a raise, exit, os-exit or hang where ``at`` says), and two
    faults of its own: bad input (``data``) and an object that does not pickle."""

    class Params(FaultSource.Params):
        fault: str = "none"
        at: str = "init"

    def __init__(self, base_dir=".", **params):
        if params.get("fault") == "data":
            raise DataError("no such drive")
        super().__init__(base_dir, **params)
        self.lock = threading.Lock() if self.params.fault == "unpicklable" else None

    @property
    def target(self):
        if self.params.fault == "dict-target":
            return {"color": "red"}
        if self.params.fault == "float-roi":
            return Target(color="red", roi=(1.5, 2.5, 50, 50))
        if self.params.fault == "int-color":
            return Target(color=5)
        return super().target


def _built(timeout_s=SETUP_TIMEOUT_S, **params):
    spec = PluginSpec("s", _Source, params, "tests", "0")
    return built_source(partial(spec.build, base_dir=Path(".")), "set-up", "sequences[0]",
                        timeout_s)


def test_a_good_source_comes_back_built_with_its_target_and_rate():
    built = _built()
    assert isinstance(built.source, _Source) and built.source.params.fault == "none"
    assert built.target.color == "red" and built.fps == 10.0


@pytest.mark.parametrize("fault, at, line", [
    ("raise", "init", "(construction): RuntimeError: fault-kinds: raised in the source's init"),
    ("raise", "camera", "(its camera): RuntimeError: fault-kinds: raised in the source's came"),
    ("exit", "init", "(construction): SystemExit: 5"),
    ("os-exit", "init", "its set-up ended its process (exit code 7)"),
    ("os-exit", "camera", "its set-up ended its process (exit code 7)"),
    ("dict-target", "init", "(its target): TypeError: it returned dict, not a ttcbench.Target"),
    # a target no config could give: the record refused it after every cell had run, once
    ("float-roi", "init", "(its target): TypeError: its roi (1.5, 2.5, 50, 50) is none a config "
     "could give (Input should be a valid integer, got a number with a fractional part)"),
    ("int-color", "init", "(its target): TypeError: its color 5 is none a config could give "
     "(Input should be a valid string)")])
def test_a_source_that_fails_in_set_up_stands_in_as_a_broken_source(fault, at, line):
    """Before the child, os._exit in a constructor ended the whole run with code 7."""
    built = _built(fault=fault, at=at)
    assert isinstance(built.source, BrokenSource) and np.isnan(built.fps)
    with pytest.raises(SourceSetupError, match=line.replace("(", r"\(").replace(")", r"\)")):
        list(built.source.frames())


def test_a_raise_keeps_its_traceback_for_the_errors_log():
    built = _built(fault="raise", at="camera")
    assert "Traceback" in built.source.original and "in camera" in built.source.original


def test_a_source_that_hangs_in_set_up_is_stopped_at_the_limit():
    t0 = time.monotonic()
    built = _built(timeout_s=1.0, fault="hang")
    assert time.monotonic() - t0 < 30
    assert "did not finish within 1 s" in built.source.message


def test_bad_input_stays_a_config_error_naming_the_entry():
    with pytest.raises(ConfigError, match=r"^sequences\[0\]\.set-up: no such drive$"):
        _built(fault="data")


def test_a_source_that_does_not_pickle_is_built_in_this_process():
    """Against the contract, but ``--workers 0`` ran it before the child: it still does."""
    built = _built(fault="unpicklable")
    assert isinstance(built.source, _Source) and built.fps == 10.0


@pytest.mark.parametrize("cell, setup", [("none", None), ("auto", SETUP_TIMEOUT_S),
                                         (30.0, SETUP_TIMEOUT_S), (7200.0, 7200.0)])
def test_the_set_up_limit_follows_the_cell_limit_never_below_its_own(cell, setup):
    assert setup_timeout(cell) == setup


class _Picky(Segmenter):
    """Crashes on a red target and refuses (its own check) a target with no colour."""

    name = "picky"

    def __init__(self, target=None, **params):
        super().__init__(target, **params)
        if target.color == "red":
            raise RuntimeError("crashed on red")
        if target.color is None:
            raise ParamError("segmenter 'picky': needs a colour")

    def segment(self, frame):
        return None


def test_a_segmenters_crash_on_one_sequence_still_lets_its_checks_refuse_the_next():
    """The check in the child stopped at the first crash: the next sequence's refusal came
    only as failed cells instead of exit 2."""
    from types import SimpleNamespace

    from ttcbench._run.resolve import _check_segmenters

    config = SimpleNamespace(
        segmenters=[PluginSpec("picky", _Picky, {}, "tests", "0")],
        sequences=[SimpleNamespace(name="a", target=Target(color="red")),
                   SimpleNamespace(name="b", target=Target())])
    with pytest.raises(ConfigError, match=r"segmenters\[0\] on sequence 'b': .*needs a colour"):
        _check_segmenters(config, 60.0)


class _Stuck(Segmenter):
    """Hangs in its constructor."""

    name = "stuck"

    def __init__(self, target=None, **params):
        super().__init__(target, **params)
        time.sleep(300)

    def segment(self, frame):
        return None


def test_a_segmenter_that_hangs_in_its_constructor_holds_the_check_no_longer_than_its_cells():
    """The check held it a fixed 60 s whatever --cell-timeout said."""
    from types import SimpleNamespace

    from ttcbench._run.resolve import _check_segmenters

    config = SimpleNamespace(segmenters=[PluginSpec("stuck", _Stuck, {}, "tests", "0")],
                             sequences=[SimpleNamespace(name="a", target=Target(color="red"))])
    t0 = time.perf_counter()
    _check_segmenters(config, 1.0)  # its cells fail later, with the time-out line
    assert time.perf_counter() - t0 < 20


def test_an_isolated_call_whose_answer_does_not_pickle_says_so():
    """It ended its child silently before: 'ended its process (exit code 0)'."""
    from ttcbench._process.isolated import UnpicklableResultError, call_isolated

    with pytest.raises(UnpicklableResultError, match="the call returned what does not pickle"):
        call_isolated(threading.Lock, timeout_s=30, what="the call")
