"""``report.html`` in a real browser: it renders, is not blank, and shows every leaderboard row."""

from __future__ import annotations

import csv
import re
import shutil
import subprocess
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


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("html")
    cfg = write_config(root / "c.yaml", {
        "name": "html", "description": "three short <scenes> & a check",
        "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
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
        assert rendered == len(list(csv.DictReader(fh))) == 2
