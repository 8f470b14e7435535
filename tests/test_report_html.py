"""``report.html`` in a real browser: it renders, is not blank, shows every leaderboard row, and
every table sorts by a click on a header with no error in the console."""

from __future__ import annotations

import csv
import json
import math
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import cv2
import numpy as np
import pytest

from .conftest import run_cli, short_scene, write_config

BROWSERS = ("chromium", "chromium-browser", "google-chrome")


def _browser() -> str:
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    pytest.skip("no Chromium to open report.html in (.ci/run installs the Debian 'chromium' "
                "package when it runs as root)")


def _chromium(browser: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                           "--hide-scrollbars", *args], capture_output=True, text=True,
                          timeout=120, check=False)


def _have(kind: str, name: str) -> bool:
    from ttcbench._api.host import load_plugins

    return name in load_plugins().names(kind)


#: with the built-in plugins, a warnings table (policies) and a segmenters table of two rows;
#: the core alone (its own test environment) has the reference plugins only
BUILT_INS = _have("segmenter", "color") and _have("policy", "threshold")


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("html")
    cfg = write_config(root / "c.yaml", {
        "name": "html", "description": "three short <scenes> & a check",
        "segmenters": ["saturated", "color" if BUILT_INS else {"saturated": {"s_min": 60}}],
        "models": ["inverse-line", "twopoint"],
        "policies": ["threshold", "hysteresis"] if BUILT_INS else [],
        "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i, frames=30)}
                      for i in range(3)]})
    res = run_cli("run", str(cfg), "--out", str(root / "out"), "--quiet", "--workers", "1")
    assert res.returncode == 0, res.stderr
    return root / "out"


def test_report_is_self_contained(report: Path):
    text = (report / "report.html").read_text()
    assert not re.search(r'(src|href)="https?://', text)  # viewable without network access
    assert text.count("data:image/png;base64,") >= 3  # the plots are embedded
    assert "<h2>s0</h2>" in text and "Provenance" in text
    # the config's description, escaped
    assert "three short &lt;scenes&gt; &amp; a check" in text


def test_report_renders_every_leaderboard_row_in_chromium(report: Path, tmp_path: Path):
    browser = _browser()
    url = (report / "report.html").resolve().as_uri()
    shot = tmp_path / "shot.png"
    res = _chromium(browser, f"--screenshot={shot}", "--window-size=1200,1600", url)
    assert shot.is_file(), res.stderr[-2000:]
    image = cv2.imread(str(shot), cv2.IMREAD_GRAYSCALE)
    assert image is not None and image.shape == (1600, 1200)
    assert float(np.std(image)) > 10 and float(np.mean(image < 200)) > 0.01, "a blank page"
    dom = _chromium(browser, "--dump-dom", url).stdout
    table = re.search(r'<table class="sortable" id="leaderboard">(.*?)</table>', dom, re.S)
    assert table is not None, dom[:2000]
    rendered = len(re.findall(r"<tr>", table.group(1).split("<tbody>", 1)[1]))
    with (report / "leaderboard.csv").open() as fh:
        assert rendered == len(list(csv.DictReader(fh))) == 4


#: run first in the page: every error and console.error is kept
_CATCH = ("<script>window.__errors = []; window.addEventListener('error', function (e) "
          "{ __errors.push(String(e.message)); }); var _ce = console.error; console.error = "
          "function () { __errors.push(Array.from(arguments).join(' ')); _ce.apply(console, "
          "arguments); };</script>")
#: run last: click the header of each table's last numeric column (its second one when that
#: is constant), as a person would, then record the errors
_CLICK = """<script>
document.querySelectorAll("table.sortable").forEach(function (table) {
  var heads = Array.from(table.tHead.rows[0].cells), body = table.tBodies[0];
  var pick = -1;
  heads.forEach(function (th, i) {
    var vals = Array.from(body.rows).map(function (tr) { return tr.cells[i].dataset.v; });
    if (vals.every(function (v) { return v !== undefined; }) && new Set(vals).size > 1) pick = i;
  });
  if (pick < 0) pick = 1;
  heads[pick].click();
  table.dataset.clicked = pick;
});
document.body.dataset.errors = JSON.stringify(window.__errors);
</script>"""


class _Tables(HTMLParser):
    """Each table's id, clicked column and, per body row, the cells' (data-v, text)."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: dict[str, dict] = {}
        self.errors: list[str] | None = None
        self._table: dict | None = None
        self._cell: list | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body" and "data-errors" in a:
            self.errors = json.loads(a["data-errors"])
        if tag == "table" and "sortable" in (a.get("class") or ""):
            self._table = {"clicked": int(a.get("data-clicked", -1)), "rows": [],
                           "dir": None}
            self.tables[a["id"]] = self._table
        elif self._table is not None and tag == "th" and a.get("data-dir"):
            self._table["dir"] = a["data-dir"]
        elif self._table is not None and tag == "tr":
            self._table["rows"].append([])
        elif self._table is not None and tag == "td":
            self._cell = [a.get("data-v"), ""]
            self._table["rows"][-1].append(self._cell)

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data

    def handle_endtag(self, tag):
        if tag == "td":
            self._cell = None
        elif tag == "table":
            self._table = None


def test_every_table_sorts_by_a_click_with_no_console_error(report: Path, tmp_path: Path):
    browser = _browser()
    page = (report / "report.html").read_text()
    assert "<head>" in page and "</body>" in page
    page = page.replace("<head>", "<head>" + _CATCH, 1).replace("</body>", _CLICK + "</body>")
    test_page = tmp_path / "report.html"
    test_page.write_text(page)
    dom = _chromium(browser, "--virtual-time-budget=5000", "--dump-dom",
                    test_page.resolve().as_uri()).stdout
    parsed = _Tables()
    parsed.feed(dom)
    assert parsed.errors == [], parsed.errors
    expected = {"leaderboard", "leaderboard-all", "heatmap", "segmenters",
                *(["warnings"] if BUILT_INS else [])}
    assert expected <= set(parsed.tables), sorted(parsed.tables)
    for table_id, table in parsed.tables.items():
        rows = [r for r in table["rows"] if r]
        col = table["clicked"]
        assert col >= 0 and table["dir"] == "up", f"{table_id}: the click did not sort"
        keys = [r[col][0] for r in rows]
        assert all(k is not None for k in keys), f"{table_id}: column {col} holds no numbers"
        numbers = [float(k) for k in keys if k != ""]
        assert numbers == sorted(numbers), f"{table_id}: {numbers}"
        assert len(set(numbers)) > 1 or table_id == "heatmap", f"{table_id}: a constant column"
        missing = [i for i, k in enumerate(keys) if k == ""]
        assert missing == list(range(len(numbers), len(keys))), f"{table_id}: '-' not last"
        assert all(math.isfinite(x) or x == math.inf for x in numbers)
