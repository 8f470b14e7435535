"""MkDocs hook: every installed plugin's parameters, from its pydantic model, at build time.

In a page, ``<!-- parameters KIND -->`` (``source``, ``segmenter``, ``model``, ``policy``) is
replaced by a section per plugin of that kind: where it comes from, its description and the
table :func:`ttcbench._api.describe.parameters_markdown` makes (the same as
``ttcbench plugins NAME`` prints). No table is a hand copy of the code.
"""

from __future__ import annotations

import re

_MARK = re.compile(r"<!-- parameters (source|segmenter|model|policy) -->")


def _section(kind: str) -> str:
    from ttcbench._api.describe import parameters_markdown
    from ttcbench._api.host import load_plugins

    host = load_plugins()
    parts = []
    for name in host.names(kind):
        info = host.get(kind, name)
        parts.append(f"### `{name}`\n\n{info.description} ({info.distribution} "
                     f"{info.version})\n\n{parameters_markdown(info.cls.Params)}")
    return "\n".join(parts) or "(none installed)\n"


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001
    """Replace each parameters marker with the sections of its kind."""
    return _MARK.sub(lambda m: _section(m.group(1)), markdown)
