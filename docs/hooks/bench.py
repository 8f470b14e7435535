"""MkDocs hook: the speed figures of the docs, summarised from ``results/bench/bench.csv``.

``<!-- bench results/bench/bench.csv -->`` in a page becomes a table: items 1 and 2 (one row
per segmenter x model) as the range over each segmenter's models, every other item (but the
live latency, which has its own table, ``latency.md``) as it is, with its target and
verdict. Nothing is copied by hand: a new ``ttcbench bench`` changes the page.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_MARK = re.compile(r"<!-- bench (\S+?) -->")
#: the items given one row per pair: summarised per segmenter
_PER_PAIR = ("1 ", "2 ")


def _num(text: str) -> str:
    v = float(text)
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"


def bench_table(path: Path) -> str:
    """The summary table of one ``bench.csv``."""
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    lines = ["| figure | case | measured | target | met |", "|---|---|---|---|---|"]
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        if r["item"].startswith(_PER_PAIR):
            seg = r["case"].split(" x ")[0]
            groups.setdefault((r["item"], seg), []).append(r)
    for (item, seg), mine in groups.items():
        values = sorted(float(r["value"]) for r in mine)
        met = sum(r["ok"] == "yes" for r in mine)
        judged = sum(r["ok"] in ("yes", "no") for r in mine)
        lines.append(f"| {item[2:]} | {seg} x {len(mine)} models | {_num(str(values[0]))}-"
                     f"{_num(str(values[-1]))} {mine[0]['unit']} | {mine[0]['target']} | "
                     + (f"{met} of {judged}" if judged else "") + " |")
    for r in rows:
        if r["item"].startswith(_PER_PAIR) or r["item"].startswith("8 "):
            continue
        met = {"yes": "yes", "no": "**no**"}.get(r["ok"], "")
        lines.append(f"| {r['item'][2:]} | {r['case']} | {_num(r['value'])} {r['unit']} | "
                     f"{r['target']} | {met} |")
    return "\n".join(lines) + "\n"


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    """Replace each bench marker with the summary of the file it names."""
    from mkdocs.exceptions import PluginError

    def table(m: re.Match[str]) -> str:
        path = ROOT / m.group(1)
        if not path.is_file():
            raise PluginError(f"{page.file.src_uri}: '{m.group(1)}' is not in the repository "
                              "(run `ttcbench bench --out results/bench`)")
        return bench_table(path)

    return _MARK.sub(table, markdown)
