"""The progress of a run: a bar on a terminal, a plain line every few seconds elsewhere."""

import io
import time

from ttcbench._run.progress import Progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_gets_a_bar_with_cells_frames_and_the_steps_after_them():
    out = _Tty()
    bar = Progress(4, stream=out, frames={"a": 100, "b": 100})
    bar.frames("a", 50)
    bar._bar.refresh()
    assert "0/4 cells, 50/200 frames" in out.getvalue()
    bar.advance(2, "a")  # a finished: all its frames count
    bar._bar.refresh()
    assert "2/4 cells, 100/200 frames" in out.getvalue()
    bar.advance(2, "b")
    bar.step("scoring")  # the bar ends full; the step has its own line
    text = out.getvalue()
    assert "4/4 cells, 200/200 frames" in text and text.rstrip().endswith("; scoring")
    bar.close()


def test_elsewhere_a_plain_line_every_few_seconds_and_one_per_step():
    out = io.StringIO()
    bar = Progress(4, stream=out, frames={"a": 100, "b": 100}, every_s=0.05)
    bar.frames("a", 10)
    assert out.getvalue() == ""  # not yet: the first line comes after every_s
    time.sleep(0.06)
    bar.frames("a", 50)
    lines = out.getvalue().splitlines()
    assert len(lines) == 1 and "0/4 cells, 50/200 frames" in lines[0] and "left" in lines[0]
    bar.frames("a", 60)
    assert len(out.getvalue().splitlines()) == 1  # at most one line per every_s
    bar.advance(4, "b")
    bar.step("report.html")
    last = out.getvalue().splitlines()[-1]
    assert "4/4 cells" in last and last.endswith("; report.html")
    assert "\x1b" not in out.getvalue()  # no terminal codes in a log
