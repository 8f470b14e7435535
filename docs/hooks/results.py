"""MkDocs hook: the result tables and figures of the docs come from ``results/``, at build time.

In a page, ``<!-- include results/paper/leaderboard.md -->`` is replaced by that file and
``<!-- csv results/bench/bench.csv -->`` by that CSV as a table; a figure linked as
``results/.../x.png`` is copied into the site from the repository. A missing file fails the
build: no page shows a figure that ``make results`` did not write.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]
_INCLUDE = re.compile(r"<!-- include (\S+?)(?: rows=(\d+))? -->")
_CSV = re.compile(r"<!-- csv (\S+?) -->")
_FIGURE = re.compile(r"\]\((results/[^)\s]+\.(?:png|jpg|svg))\)")


def _file(path: str, page: str) -> Path:
    found = ROOT / path
    if not found.is_file():
        raise PluginError(f"{page}: '{path}' is not in the repository (run `make results`)")
    return found


def _include(match: re.Match[str], page: str) -> str:
    text = _file(match.group(1), page).read_text(encoding="utf-8")
    rows = match.group(2)
    if rows is None:
        return text
    lines = text.splitlines()  # a Markdown table's head, rule and the first rows
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    table = lines[start:start + 2 + int(rows)]
    rest = [line for line in lines[start:] if not line.startswith("|")]
    return "\n".join([*lines[:start], *table, "", *rest])


def _csv(match: re.Match[str], page: str) -> str:
    with _file(match.group(1), page).open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        return ""
    head, body = rows[0], rows[1:]
    return "\n".join(["| " + " | ".join(head) + " |", "|" + "---|" * len(head),
                      *("| " + " | ".join(r) + " |" for r in body)])


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    """Replace the include and csv markers of a page with the files they name."""
    where = page.file.src_uri
    markdown = _INCLUDE.sub(lambda m: _include(m, where), markdown)
    return _CSV.sub(lambda m: _csv(m, where), markdown)


def on_files(files: Files, config) -> Files:  # noqa: ANN001
    """Add the result figures the pages link to, from the repository's ``results/``."""
    docs = Path(config["docs_dir"])
    wanted = {m.group(1) for page in docs.glob("*.md")
              for m in _FIGURE.finditer(page.read_text(encoding="utf-8"))}
    for path in sorted(wanted):
        _file(path, "the docs")  # fails the build when make results did not write it
        files.append(File(path, src_dir=str(ROOT), dest_dir=config["site_dir"],
                          use_directory_urls=config["use_directory_urls"]))
    return files
