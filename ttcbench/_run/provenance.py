"""``run.json``: what produced a run (config, versions, revision, seeds, timings).

Builds the :class:`~ttcbench._record.RunRecord` of a run.
"""

from __future__ import annotations

import platform
import subprocess
import sys
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any

from ttcbench import __version__
from ttcbench._paths import data_cache_dir, data_dir
from ttcbench._record import ExecutorInfo, RunRecord, TargetSpec
from ttcbench._run.executors import default_workers
from ttcbench._run.resolve import PluginSpec, RunConfig

__all__ = ["provenance"]

_LIBRARIES = ("numpy", "opencv-python-headless", "pluggy", "pydantic", "PyYAML", "matplotlib")


def _git_revision() -> str | None:
    """The commit of ttcbench's own checkout (None for an installed release)."""
    root = Path(__file__).resolve().parents[2]
    if not (root / ".git").exists() or not (root / "ttcbench" / "__init__.py").is_file():
        return None
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                             text=True, timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def _spec(p: PluginSpec[Any]) -> dict[str, Any]:
    return {"plugin": p.name, "label": p.label, "params": p.params,
            "distribution": p.distribution, "version": p.version}


def _version(lib: str) -> str | None:
    try:
        return metadata.version(lib)
    except metadata.PackageNotFoundError:
        return None


def _portable(value: Any, roots: dict[str, str]) -> Any:
    """Write the data folders as ``${TTCBENCH_DATA}`` etc., so records name no machine path.

    Only a whole path or a path prefix followed by ``/`` is replaced (``/data`` in
    ``/database`` is not).
    """
    if isinstance(value, str):
        for root, name in roots.items():
            if value == root or value.startswith(root.rstrip("/") + "/"):
                return "${" + name + "}" + value[len(root.rstrip("/")):]
        return value
    if isinstance(value, dict):
        return {k: _portable(v, roots) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_portable(v, roots) for v in value]
    return value


def provenance(config: RunConfig, timings: dict[str, float], versions: dict[str, str],
               workers: int, *, ranked_by: str, notes: list[str],
               failed: dict[tuple[str, str], str],
               executor: ExecutorInfo | None = None) -> RunRecord:
    """The record of a run of ``config``: what ran, where, how it ranked, what failed."""
    # the longer root first: the cache may lie inside the data folder
    base = config.path.parent if config.path is not None else None
    roots = sorted(((str(data_dir(base)), "TTCBENCH_DATA"),
                    (str(data_cache_dir()), "TTCBENCH_DATA_CACHE")), key=lambda r: -len(r[0]))
    data: dict[str, Any] = _portable(_record(config, timings, versions, workers), dict(roots))
    return RunRecord.model_validate({
        **data, "executor": executor, "notes": notes, "ranked_by": ranked_by,
        # the status of the pairs with failed cells: `report` and `leaderboard` keep it
        "failed": [{"segmenter": seg, "model": model, "status": status}
                   for (seg, model), status in failed.items()]})


def _record(config: RunConfig, timings: dict[str, float], versions: dict[str, str],
            workers: int) -> dict[str, Any]:
    return {
        "name": config.name,
        "description": config.raw.get("description") or "",
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "config": config.raw,
        "sequences": [{"name": s.name, **_spec(s.source_spec), "scenario": s.meta.scenario,
                       "seed": s.meta.seed, "split": s.meta.split, "fps": s.meta.fps,
                       "target": TargetSpec(color=s.target.color, roi=s.target.roi,
                                            detections=s.target.detections)}
                      for s in config.sequences],
        "segmenters": [_spec(s) for s in config.segmenters],
        "models": [_spec(m) for m in config.models],
        "policies": [_spec(p) for p in config.policies],
        "pair_params": {f"{seg}/{model}": spec.params
                        for (seg, model), spec in config.pair_models.items()},
        "metrics": config.metrics.model_dump(mode="json"),
        "seeds": {s.name: s.meta.seed for s in config.sequences if s.meta.seed is not None},
        "versions": {"ttcbench": __version__, "python": sys.version.split()[0],
                     **{lib: _version(lib) for lib in _LIBRARIES}, **versions},
        "git_revision": _git_revision(),
        "machine": {"platform": platform.platform(), "cpu": platform.machine(),
                    "cores": default_workers(), "workers": workers},
        "timings_s": timings,
    }
