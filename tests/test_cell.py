"""The cell module: columns by origin, predictions.csv round trip, and the one-place rule."""

import csv
import io
import re
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import _cell
from ttcbench._api.host import load_plugins
from ttcbench._cell import COLUMNS, Column, read_predictions, write_predictions
from ttcbench._cell.parquet import read_predictions_parquet, write_predictions_parquet
from ttcbench._files import fmt
from ttcbench._run.options import ExecOptions
from ttcbench._run.resolve import parse_config
from ttcbench._run.runner import run
from ttcbench._score import metrics
from ttcbench._score.metrics import Metric

from .conftest import short_scene


def _host():
    ep = metadata.EntryPoint(name="extra", value="tests.plugins.inprocess.extra", group="ttcbench")
    return load_plugins(strict=True, entry_points=[*metadata.entry_points(group="ttcbench"), ep])


def test_predictions_round_trip_losslessly(host, tmp_path: Path):
    cfg = parse_config({"name": "t", "segmenters": ["saturated"], "models": ["inverse-line"],
                        "sequences": [{"name": "a", "seeds": [1], "synthetic":
                                       short_scene(frames=20)}]}, host)
    res = run(cfg, tmp_path, ExecOptions(plots=False))
    back = read_predictions(tmp_path / "predictions.csv")
    from_parquet, costs = read_predictions_parquet(tmp_path / "predictions.parquet")
    (key, cell), = res.cells.items()
    for c in COLUMNS:
        np.testing.assert_array_equal(back[key][c], cell[c], err_msg=c.name)
        np.testing.assert_array_equal(from_parquet[key][c], cell[c], err_msg=c.name)
    assert back[key].meta.fps == cell.meta.fps == from_parquet[key].meta.fps
    assert costs[key] == cell.costs
    assert cell.meta.scenario == "a" and cell.meta.seed == 1
    # the detected box is recorded per frame
    assert np.isfinite(cell[_cell.BBOX_W]).sum() == np.isfinite(cell[_cell.SIZE_MEAS]).sum()


def test_a_new_column_and_metric_touch_only_the_cell_and_metrics_modules(monkeypatch,
                                                                         tmp_path: Path):
    """Declaring one Column and one Metric is all the core needs for a new per-frame output.

    The plugin (tests/plugins/inprocess/extra.py) reports ``confidence`` in
    ``Estimate.extra`` and has a policy that reads it; nothing else in the core is told about
    either: the metric, declared to be shown on the board and with an interval, reaches
    leaderboard.csv (with its interval), leaderboard.md and report.html.
    """
    conf = Column("confidence", "ratio", "how sure the model is", "estimate")
    mean_conf = Metric("confidence_mean", "ratio", "mean over frames",
                       lambda s: float(np.nanmean(np.concatenate(
                           [c[conf] for c in s.cells]))), shown={"board": 99, "intervals": 99})
    monkeypatch.setattr(_cell, "COLUMNS", (*_cell.COLUMNS, conf))
    monkeypatch.setattr(metrics, "METRICS", (*metrics.METRICS, mean_conf))
    cfg = parse_config({"name": "t", "segmenters": ["saturated"], "models": ["confident"],
                        "policies": ["confidence-gate"],
                        "sequences": [{"name": "a", "synthetic": short_scene(frames=10)}]},
                       _host())
    run(cfg, tmp_path, ExecOptions(plots=False))
    with (tmp_path / "predictions.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["confidence"]) for r in rows] == [k / 10 for k in range(10)]
    with (tmp_path / "leaderboard.csv").open() as fh:
        board, = csv.DictReader(fh)
    assert float(board["confidence_mean"]) == pytest.approx(0.45)
    with (tmp_path / "warnings_per_sequence.csv").open() as fh:
        warned, = csv.DictReader(fh)
    assert warned["alarm_onsets"] == "1"  # from frame 5, where the column reads 0.5: read
    assert {"confidence_mean_ci_lo", "confidence_mean_ci_hi"} <= set(board)
    full = (tmp_path / "leaderboard.md").read_text().split("## The board's metrics")[1]
    head = full.strip().splitlines()[0].split(" | ")
    assert head[-1] == "confidence_mean (%) |"
    assert re.search(r'<th class="num"[^>]*>confidence_mean</th>',
                     (tmp_path / "report.html").read_text())


def test_reading_a_bad_predictions_file_names_line_and_column(tmp_path: Path):
    path = tmp_path / "predictions.csv"
    write_predictions(path, [])
    text = path.read_text().strip().split(",")
    row = ["s", "g", "m", "0", "0", "30"] + ["x"] + [""] * (len(text) - 7)
    path.write_text(",".join(text) + "\n" + ",".join(row) + "\n")
    from ttcbench.errors import DataError

    with pytest.raises(DataError, match=r"predictions.csv:2: detected: expected a number"):
        read_predictions(path)


_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(-10**16, 10**16).map(float),
    st.sampled_from([0.0, -0.0, 1e15, -1e15, 1e15 - 1, 0.5, 1e-300]))


@settings(max_examples=60, deadline=None)
@given(data=st.data(), n=st.integers(1, 12), fps=st.sampled_from([30.0, 9.9987, 25, 1e-3]),
       name=st.sampled_from(["a", "x,y", 'say "hi"', "inverse-kalman(motion=ca)"]))
def test_predictions_are_written_as_the_per_value_rule_writes_them(data, n, fps, name):
    """The column-wise writer gives the bytes of csv.writer over fmt(v, None) per value."""
    columns = {c.name: (np.arange(n, dtype=float) if c.integer else
                        np.array(data.draw(st.lists(_VALUES, min_size=n, max_size=n))))
               for c in COLUMNS}
    cell = _cell.Cell(_cell.CellKey(name, "seg", "m"), _cell.CellMeta(fps=fps, scenario=name),
                      columns)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    for k in range(n):
        values = [int(cell[c][k]) if c.integer else cell[c][k] for c in COLUMNS]
        w.writerow([fmt(v, None) for v in [*cell.key, values[0], cell[_cell.FRAME][k] / fps,
                                           fps, *values[1:]]])
    assert _cell.prediction_lines(cell) == buf.getvalue()


@settings(max_examples=40, deadline=None)
@given(data=st.data(), lengths=st.lists(st.integers(1, 9), min_size=0, max_size=4),
       fps=st.sampled_from([30.0, 9.9987, 1e-3]),
       name=st.sampled_from(["a", "x,y", "inverse-kalman(motion=ca)", "\u00e9t\u00e9"]))
def test_parquet_predictions_round_trip_bit_for_bit(tmp_path_factory, data, lengths, fps,
                                                    name):
    """Every value (nan, inf, -0.0, 1e-300, big integers), key and cost reads back as written."""
    cells = []
    for i, n in enumerate(lengths):
        columns = {c.name: (np.arange(n, dtype=float) if c.integer else
                            np.array(data.draw(st.lists(_VALUES, min_size=n, max_size=n))))
                   for c in COLUMNS}
        costs = data.draw(st.none() | st.builds(
            _cell.Costs, st.integers(0, 10**6), st.floats(allow_nan=True, width=64),
            st.integers(0, 10**6), st.floats(allow_nan=True, width=64)))
        key = _cell.CellKey(f"{name}-{i}", "seg", "m")
        cells.append(_cell.Cell(key, _cell.CellMeta(fps=fps, scenario=name), columns, costs))
    path = tmp_path_factory.mktemp("pq") / "predictions.parquet"
    write_predictions_parquet(path, cells)
    back, costs = read_predictions_parquet(path)
    assert list(back) == [c.key for c in cells]
    for cell in cells:
        for c in COLUMNS:
            a, b = back[cell.key][c], cell[c]
            assert a.tobytes() == b.tobytes() or ((np.isnan(a) == np.isnan(b)).all() and \
                np.array_equal(a[~np.isnan(a)], b[~np.isnan(b)])), c.name
        if cell.costs is not None and not np.isnan(cell.costs.as_array()).all():
            assert np.array_equal(costs[cell.key].as_array(), cell.costs.as_array(),
                                  equal_nan=True)


def test_a_damaged_parquet_file_is_one_line(tmp_path: Path):
    from ttcbench.errors import DataError

    path = tmp_path / "predictions.parquet"
    path.write_bytes(b"PAR1 not really")
    with pytest.raises(DataError, match="not a readable Parquet file"):
        read_predictions_parquet(path)


def test_writing_parquet_does_not_import_pandas(tmp_path: Path):
    # pyarrow.array() imports pandas to look for pandas objects: half a second of every run
    import subprocess
    import sys

    out = tmp_path / "p.parquet"
    code = ("import sys, pathlib, numpy as np\n"
            "from ttcbench import _cell\n"
            "from ttcbench._cell.parquet import write_predictions_parquet\n"
            "cols = {c.name: np.arange(3.0) for c in _cell.COLUMNS}\n"
            "meta = _cell.CellMeta(fps=30.0, scenario='s')\n"
            "cell = _cell.Cell(_cell.CellKey('s', 'seg', 'm'), meta, cols)\n"
            f"write_predictions_parquet(pathlib.Path({str(out)!r}), [cell])\n"
            "assert 'pandas' not in sys.modules, 'pandas imported'\n")
    subprocess.run([sys.executable, "-c", code], check=True)
    back, _ = read_predictions_parquet(out)
    assert list(back) == [_cell.CellKey("s", "seg", "m")]
