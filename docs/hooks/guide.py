"""MkDocs hook: "which segmenter for which footage", its figures read from ``results/``.

In a page, ``<!-- segmenter-guide -->`` is replaced by a table: the kind of footage, the
segmenter to use on it, and what the reference runs measured on scenes of that kind. Each
figure is the median relative TTC error (``rte_median``) of the segmenter with the named model
in the suite's ``per_sequence.csv``, the median over a scene's seeds; the cost is the
segmenter's ``seg_us_per_frame`` in ``results/hard/segmenters.csv`` (640x480 frames). The
footage, the scenes and the models are written here; the numbers never are: a new
``make results`` changes them, and a missing file or scene fails the build.
"""

from __future__ import annotations

import csv
import functools
import re
import statistics
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_MARKER = re.compile(r"<!-- segmenter-guide -->")
_COST_RUN = "results/hard"


@dataclass(frozen=True)
class Evidence:
    """Scenes of one suite, scored with one model; ``metric`` per scene, or their range."""

    suite: str
    scenes: tuple[str, ...]
    model: str = "inverse-kalman"
    metric: str = "rte_median"
    label: str = ""  # what to call the scenes (default: their names)


@dataclass(frozen=True)
class Row:
    footage: str
    use: str
    evidence: tuple[Evidence, ...]
    note: str = ""


_CYLINDER = ("braking", "accelerating", "stop-short", "flicker", "bob", "occlusion",
             "out-of-frame", "distractor")
GUIDE = (
    Row("an obstacle of a known, distinct colour (the paper's scenes; red lamps)", "color",
        (Evidence("hard", ("flicker", "bob", "occlusion", "out-of-frame", "distractor")),)),
    Row("a dark or distinct object on a plain or textured background, no colour cue (the "
        "spray can, the paper scenes without colour)", "contour",
        (Evidence("hard", _CYLINDER, label="the hard suite's cylinder scenes"),
         Evidence("hard", ("printed-box",)))),
    Row("a textured obstacle with corners: a car's rear, a printed box", "keypoints",
        (Evidence("hard", ("car-rear", "printed-box")),)),
    Row("a looming surface with no outline: a wall, a corridor's end; a textured object "
        "filling the view", "expansion",
        (Evidence("hard", ("car-rear", "wall")),
         Evidence("real", ("byu-can",), metric="cf_err_median_2s",
                  label="the real can, collision frame"))),
    Row("texture without corners or outline: a painted wall, a door, a car's rear under blur "
        "and JPEG; a camera that shakes", "direct",
        (Evidence("hard", ("car-rear", "printed-box", "wall")),
         Evidence("real-camera", ("corridor-wall", "corridor-door"), model="imm",
                  label="the degraded renders"))),
    Row("boxes from your own detector or tracker (YOLO-style, MOT files)", "boxes", (),
        note="as good as the boxes; no image work"),
)


@functools.cache
def _rows(path: Path) -> list[dict[str, str]]:
    """A CSV's rows, read once per build (every scene of a suite looks into the same file)."""
    if not path.is_file():
        raise FileNotFoundError(f"'{path.relative_to(ROOT)}' is not in the repository "
                                "(run `make results`)")
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def scene_value(suite: str, scene: str, segmenter: str, model: str, metric: str) -> float:
    """The median over ``scene``'s seeds (``scene-s1``, ...) of one pair's metric."""
    rows = _rows(ROOT / "results" / suite / "per_sequence.csv")
    values = [float(r[metric]) for r in rows
              if r["segmenter"] == segmenter and r["model"] == model and r[metric] != ""
              and (r["sequence"] == scene or re.fullmatch(rf"{re.escape(scene)}-s\d+",
                                                          r["sequence"]))]
    if not values:
        raise KeyError(f"no '{scene}' of {segmenter} / {model} with {metric} in "
                       f"results/{suite}/per_sequence.csv")
    return statistics.median(values)


def _show(value: float, metric: str) -> str:
    if metric.startswith("cf_err"):
        return f"{value:.2g} frames"
    return f"{100 * value:.2g} %"


def _evidence(seg: str, ev: Evidence) -> str:
    values = [scene_value(ev.suite, s, seg, ev.model, ev.metric) for s in ev.scenes]
    with_model = "" if ev.model == "inverse-kalman" else f" with `{ev.model}`"
    if len(values) == 1:
        return f"{_show(values[0], ev.metric)} ({ev.label or ev.scenes[0]}){with_model}"
    if ev.label:
        lo, hi = _show(min(values), ev.metric), _show(max(values), ev.metric)
        return f"{lo} to {hi} on {ev.label}{with_model}"
    each = ", ".join(f"{_show(v, ev.metric)} ({s})" for s, v in zip(ev.scenes, values,
                                                                     strict=True))
    return each + with_model


def _cost(seg: str) -> str:
    for r in _rows(ROOT / _COST_RUN / "segmenters.csv"):
        if r["segmenter"] == seg and r["seg_us_per_frame"]:
            return f"{float(r['seg_us_per_frame']) / 1e3:.2g} ms"
    raise KeyError(f"no '{seg}' in {_COST_RUN}/segmenters.csv")


def guide_table() -> str:
    """The table, as Markdown."""
    lines = ["| footage | use | measured (median TTC error with `inverse-kalman` unless "
             "named; cost a 640x480 frame) |", "|---|---|---|"]
    for row in GUIDE:
        if row.evidence:
            measured = "; ".join(_evidence(row.use, ev) for ev in row.evidence)
            measured += f"; {_cost(row.use)}"
        else:
            measured = row.note
        lines.append(f"| {row.footage} | `{row.use}` | {measured} |")
    return "\n".join(lines) + "\n"


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    """Replace the marker with the table."""
    from mkdocs.exceptions import PluginError

    if not _MARKER.search(markdown):
        return markdown
    try:
        table = guide_table()
    except (FileNotFoundError, KeyError, ValueError) as exc:
        raise PluginError(f"{page.file.src_uri}: segmenter guide: {exc}") from None
    return _MARKER.sub(lambda _: table, markdown)
