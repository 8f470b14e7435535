"""The suites shipped with ttcbench: ``ttcbench run paper`` finds ``paper.yaml``.

A wheel carries the repository's ``configs/`` as ``ttcbench/_suites/`` (copied by the build,
see ``setup.py``); a source checkout (an editable install) reads ``configs/`` itself. A
suite's paths (``profiles/...``) resolve relative to its file, as every config's do.
"""

from __future__ import annotations

from pathlib import Path

from ttcbench._api.suggest import did_you_mean
from ttcbench._run.resolve import read_yaml
from ttcbench.errors import ConfigError

__all__ = ["config_path", "suite_dir", "suites"]

_PACKAGE = Path(__file__).resolve().parents[1]


def suite_dir() -> Path | None:
    """The folder of the shipped suites: the wheel's copy, else the checkout's ``configs/``."""
    for folder in (_PACKAGE / "_suites", _PACKAGE.parent / "configs"):
        if folder.is_dir() and any(folder.glob("*.yaml")):
            return folder
    return None


def suites() -> dict[str, tuple[Path, str]]:
    """Each shipped suite's name, file and first line of description."""
    folder = suite_dir()
    out: dict[str, tuple[Path, str]] = {}
    for path in sorted(folder.glob("*.yaml")) if folder else ():
        try:
            doc = read_yaml(path)
        except ConfigError:
            continue
        if isinstance(doc, dict):
            text = " ".join(str(doc.get("description") or "").split())
            out[path.stem] = (path, text)
    return out


def config_path(text: str | Path) -> Path:
    """The config ``text`` names: a file, else a shipped suite of that name."""
    path = Path(text)
    if path.exists() or path.suffix in (".yaml", ".yml") or "/" in str(text):
        return path
    known = suites()
    if str(text) in known:
        return known[str(text)][0]
    raise ConfigError(f"no config file '{text}' and no shipped suite of that name "
                      f"(suites: {', '.join(known) or 'none installed'})"
                      f"{did_you_mean(str(text), known)}")
