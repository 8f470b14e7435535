"""MkDocs hook: the paper's claims against the replica, computed from ``results/paper/``.

In a page, ``<!-- claims results/paper -->`` is replaced by a table: each claim of "Predicting
Collisions in Mobile Robot Navigation by Kalman Filter" (2018) that the paper suite can test,
where the paper makes it, what the reference run measured (``per_sequence.csv``, one row per
scene and pair) and the verdict, decided by the rule written beside the claim. Nothing in the
table is typed by hand: a new ``make results`` changes it, and a missing file fails the build.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_CLAIMS = re.compile(r"<!-- claims (\S+?) -->")
#: the paper's segmenter and filter, and the models its future work asks for
SEG, PAPER, BETTER, FUTURE = "color", "scalar-kalman", "inverse-kalman", ("sysid", "arima")

Cells = dict[tuple[str, str], dict[str, float]]  # (scene, model) -> metrics of color / model


def _cells(run: Path) -> tuple[list[str], Cells]:
    path = run / "per_sequence.csv"
    if not path.is_file():
        raise FileNotFoundError(f"'{path}' is not in the repository (run `make results`)")
    with path.open(newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["segmenter"] == SEG]
    scenes = list(dict.fromkeys(r["sequence"] for r in rows))
    return scenes, {(r["sequence"], r["model"]): {k: _num(v) for k, v in r.items()}
                    for r in rows}


def _num(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        return math.nan


def _pct(v: float) -> str:
    return "-" if math.isnan(v) else f"{100 * v:.3g} %"


def _frames(v: float) -> str:
    return "never" if math.isinf(v) else "-" if math.isnan(v) else f"{v:.0f}"


def _each(scenes: list[str], cells: Cells, model: str, key: str,
          show: Callable[[float], str]) -> str:
    return ", ".join(f"{s} {show(cells[(s, model)][key])}" for s in scenes)


def claim_rows(run: Path) -> list[tuple[str, str, str, str]]:
    """(claim, where the paper makes it, what the run measured, verdict), one per claim."""
    scenes, c = _cells(run)

    def v(scene: str, model: str, key: str) -> float:
        return c[(scene, model)][key]

    seg_ok = all(v(s, PAPER, "detection_rate") >= 0.95 and v(s, PAPER, "size_err_median")
                 <= 0.05 for s in scenes)
    settle = [v(s, PAPER, "filter_settle_frames") for s in scenes]
    truth = [v(s, PAPER, "filter_convergence_frames") for s in scenes]
    rte = {s: v(s, PAPER, "rte_median") for s in scenes}
    good = [s for s in scenes if rte[s] <= 0.10]
    future = {m: sum(v(s, m, "rte_median") < rte[s] for s in scenes) for m in FUTURE}
    return [
        ("colour segmentation finds the red cylinder and the green sphere", "Fig. 8",
         f"detected: {_each(scenes, c, PAPER, 'detection_rate', _pct)}; median size error: "
         f"{_each(scenes, c, PAPER, 'size_err_median', _pct)}",
         "holds" if seg_ok else "does not hold (rule: detected >= 95 %, size error <= 5 %)"),
        ("the filtered size stays close to the measurements", "Fig. 8",
         "frames until within 3 noise stds of the measurements for 10 frames: "
         + _each(scenes, c, PAPER, "filter_settle_frames", _frames),
         "holds" if all(math.isfinite(x) for x in settle) else "does not hold"),
        ("the filter converges in a little less than 10 frames (about 0.3 s)", "Fig. 8",
         "the same, per scene: " + _each(scenes, c, PAPER, "filter_settle_frames", _frames),
         "holds" if all(x <= 10 for x in settle) else "does not hold (rule: <= 10 frames)"),
        ("... with noisy measurements: the filter finds the true size fast", "Fig. 8",
         "frames until within 2 noise stds of the true size: "
         + _each(scenes, c, PAPER, "filter_convergence_frames", _frames)
         + f"; {BETTER}: " + _each(scenes, c, BETTER, "filter_convergence_frames", _frames),
         "holds" if all(x <= 10 for x in truth) else
         "only toward the measurements: it passes their noise on (rule: <= 10 frames)"),
        ("the tau margin of the filtered angle gives the time to contact", "Fig. 9",
         "median TTC error over all frames: " + _each(scenes, c, PAPER, "rte_median", _pct),
         "holds" if len(good) == len(scenes) else
         f"holds on {', '.join(good) or 'no scene'} only (rule: <= 10 %)"),
        ("future work: system identification and time-series models", "future work",
         "median TTC error: " + "; ".join(f"{m} {_each(scenes, c, m, 'rte_median', _pct)}"
                                          for m in FUTURE)
         + f"; the paper's filter {_each(scenes, c, PAPER, 'rte_median', _pct)}",
         "; ".join(f"{m} beats the paper's filter on {n} of {len(scenes)} scenes"
                   for m, n in future.items())),
    ]


def claims_table(run: Path) -> str:
    """The claim table as Markdown."""
    lines = ["| the paper claims | where | the replica measures | verdict |",
             "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {m} | {v} |" for a, b, m, v in claim_rows(run)]
    return "\n".join(lines) + "\n"


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    """Replace each claims marker with the table of the run it names."""
    from mkdocs.exceptions import PluginError

    def table(m: re.Match[str]) -> str:
        try:
            return claims_table(ROOT / m.group(1))
        except (FileNotFoundError, KeyError) as exc:
            raise PluginError(f"{page.file.src_uri}: claims of '{m.group(1)}': {exc}") from None

    return _CLAIMS.sub(table, markdown)
