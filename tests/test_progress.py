import io

from ttcbench._run.progress import Progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_shows_cells_and_eta_on_a_terminal():
    out = _Tty()
    bar = Progress(4, stream=out)
    bar.advance(2, "seq-a")
    bar.advance(2, "seq-b")
    text = out.getvalue()
    assert "2/4 cells" in text and "4/4 cells" in text and "ETA" in text
    assert text.endswith("\n")


def test_progress_is_quiet_when_not_on_a_terminal():
    out = io.StringIO()
    Progress(3, stream=out).advance(3)
    assert out.getvalue() == ""


def test_progress_follows_the_frames_of_each_sequence():
    out = _Tty()
    bar = Progress(4, stream=out, frames={"a": 100, "b": 100})
    bar.frames("a", 50)
    assert "0/4 cells, 50/200 frames" in out.getvalue()
    assert "[" + "#" * 7 + " " in out.getvalue()  # a quarter of the way
    bar.advance(2, "a")  # a finished: all its frames count
    assert "2/4 cells, 100/200 frames" in out.getvalue()
