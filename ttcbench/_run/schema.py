"""The schema of a run configuration: the whole YAML document as pydantic models.

Layout of a config file::

    name: paper
    camera: {focal_px: 500, fps: 30}      # defaults for sources that lack them
    sequences:
      - name: red-cylinder
        synthetic: {frames: 210, obstacle: {shape: cylinder, color: red}}
        target: {color: red, roi: [0, 0, 640, 480]}   # optional, overrides the source's
        seeds: [1, 2, 3]                    # optional: one sequence per seed, named <name>-s<seed>
        every: 2                            # optional: every 2nd frame (half the frame rate)
    segmenters: [{color: {}}]
    models: [scalar-kalman, {scalar-kalman: {process_std: 0.05}}]
    policies: [threshold, {probabilistic: {p: 0.9}}]   # optional: warning policies
    metrics: {horizon_frames: 300}
    output: {dir: results/paper}

This module checks the document's shape only: what each plugin's parameters mean is checked when
the document is resolved against the installed plugins (:mod:`ttcbench._run.resolve`). Top-level
keys starting with ``x-`` are ignored, so they can hold YAML anchors; strings may use
``${TTCBENCH_DATA}`` (the shared data folder) and ``${TTCBENCH_DATA_CACHE}`` (the cache of
``ttcbench data fetch``).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Any, Literal

import pydantic
from pydantic import Field, field_validator, model_validator

from ttcbench._api.params import Params, format_validation_error, schema_error
from ttcbench._paths import data_cache_dir, data_dir
from ttcbench._record import TargetSpec
from ttcbench._run.canonical import canonical
from ttcbench._score.metrics import MetricsOptions
from ttcbench.errors import ConfigError

__all__ = ["NAME", "CameraDefaults", "CellLimit", "FilterFigure", "OutputOptions", "PluginEntry",
           "RunDocument", "RunOptions", "SequenceEntry", "TargetSpec", "data_cache_dir",
           "data_dir", "prepare", "validate_document"]

#: names of runs and sequences: they become file names, so no separators or leading dots
NAME = re.compile(r"[A-Za-z0-9][\w.-]{0,79}")
_ENV = re.compile(r"\$\{(TTCBENCH_DATA|TTCBENCH_DATA_CACHE)\}")


class CameraDefaults(Params):
    """Camera values for sources that do not set their own."""

    focal_px: float | None = Field(None, gt=0)
    fps: float | None = Field(None, gt=0)


class FilterFigure(Params):
    """A segmenter x model whose filtered angle is drawn as the paper draws it."""

    segmenter: str = Field(description="segmenter label, as in the leaderboard")
    model: str = Field(description="model label, as in the leaderboard")


class OutputOptions(Params):
    """Where results go."""

    dir: str | None = Field(None, description="output folder, relative to the config; --out "
                            "overrides it")
    plots: Literal["all", "summary", "none"] = Field(
        "all", description="all plots, only the summary charts, or none (--no-plots)")
    filter_figures: list[FilterFigure] = Field(
        [], description="pairs drawn in four panels per sequence (measured angle, filtered "
        "over measured, the noisiest window, the first 30 frames), with plots: all")


#: a limit longer than a day is no limit a timer can hold (and no plugin needs it)
MAX_CELL_TIMEOUT_S = 86_400.0


#: a cell's time limit: seconds, ``auto`` (scaled with the frames) or ``none`` (no limit)
CellLimit = float | Literal["auto", "none"]


class RunOptions(Params):
    """How cells are run."""

    cell_timeout_s: CellLimit = Field(
        "auto", description="limit of one plugin's time on one sequence, s; auto: 60 s + 1 s "
        "per frame; none: no limit (--cell-timeout overrides)")

    @field_validator("cell_timeout_s")
    @classmethod
    def _positive(cls, value: Any) -> Any:
        if isinstance(value, float) and not value > 0:
            raise ValueError(f"'cell_timeout_s' must be > 0, 'auto' or 'none' (got {value:g})")
        if isinstance(value, float) and value > MAX_CELL_TIMEOUT_S:
            raise ValueError(f"'cell_timeout_s' must be at most {MAX_CELL_TIMEOUT_S:g} s (a "
                             f"day), 'auto' or 'none' (got {value:g})")
        return value


class PluginEntry(Params):
    """A plugin in a list: ``name`` or ``{name: {params}}`` (parameters checked later)."""

    name: str
    params: dict[str, Any] = {}

    @model_validator(mode="before")
    @classmethod
    def _from_yaml(cls, item: Any) -> Any:
        if isinstance(item, str):
            return {"name": item, "params": {}}
        if isinstance(item, dict) and len(item) == 1:
            (name, params), = item.items()
            if params is None:
                params = {}
            if not isinstance(params, dict):
                raise schema_error(f"{{where}}.{name}: parameters must be a mapping "
                                   f"(got {type(params).__name__})")
            return {"name": str(name), "params": params}
        raise schema_error("{where}: expected a plugin name or a one-key mapping "
                           f"{{plugin-name: {{params}}}} (got {item!r})")


Split = Literal["dev", "test"]


class SequenceEntry(Params):
    """One ``sequences`` item: a name, one source key with its parameters, a target, seeds.

    ``split`` says which data split the sequence belongs to: ``dev`` (what estimators may be
    tuned on) or ``test`` (what the board ranks by; the default: footage of one's own is
    test). A seeded entry may split its seeds: ``{dev: [1]}`` makes seed 1 dev and the
    others test. ``every: N`` keeps every N-th frame of the source (the same approach seen
    at 1/N of the frame rate, its ground truth restated on the kept frames).
    """

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str | None = None
    target: TargetSpec | None = None
    seeds: list[int] | None = None
    split: Split | dict[Split, list[int]] = "test"
    #: keep every N-th frame of the source (its frame rate over N; :mod:`ttcbench._run.every`)
    every: int = Field(1, ge=1, le=1000, strict=True)
    #: every other key: exactly one should name a source (checked against the plugins)
    source: dict[str, Any] = {}

    @model_validator(mode="before")
    @classmethod
    def _split(cls, item: Any) -> Any:
        if not isinstance(item, dict):
            raise schema_error("{where}: expected a mapping with 'name' and a source key "
                               f"(got {item!r})")
        own = {k: item[k] for k in ("name", "target", "seeds", "split", "every") if k in item}
        return {**own, "source": {k: v for k, v in item.items() if k not in own}}

    @field_validator("name", mode="before")
    @classmethod
    def _safe_name(cls, name: Any) -> Any:
        if name is not None and not (isinstance(name, str) and NAME.fullmatch(name)):
            raise schema_error("{where}: must be 1-80 letters, digits, '.', '-', '_' and "
                               f"start with a letter or digit (got {name!r})")
        return name

    @field_validator("split", mode="before")
    @classmethod
    def _split_shape(cls, split: Any) -> Any:
        ok = split in ("dev", "test") or (isinstance(split, dict) and split and all(
            k in ("dev", "test") and isinstance(v, list)
            and all(isinstance(x, int) and not isinstance(x, bool) for x in v)
            for k, v in split.items()))
        if not ok:
            raise schema_error("{where}: expected dev, test or a split of the seeds such as "
                               f"{{dev: [1]}} (got {split!r})")
        return split

    @model_validator(mode="after")
    def _split_seeds(self) -> SequenceEntry:
        if isinstance(self.split, dict):
            listed = [s for seeds in self.split.values() for s in seeds]
            if self.seeds is None:
                raise schema_error("{where}.split: a split by seed needs 'seeds' (got "
                                   f"{self.split!r}); write split: dev or split: test")
            unknown = sorted(set(listed) - set(self.seeds))
            twice = sorted({s for s in listed if listed.count(s) > 1})
            if unknown or twice:
                what = (f"seeds {unknown} are not in seeds {self.seeds}" if unknown
                        else f"seeds {twice} are in both splits")
                raise schema_error(f"{{where}}.split: {what}")
        return self

    def split_of(self, seed: int | None) -> str:
        """The split of this entry's sequence with ``seed`` (unlisted seeds are test)."""
        if isinstance(self.split, str):
            return self.split
        return next((k for k, seeds in self.split.items() if seed in seeds), "test")

    @field_validator("seeds", mode="before")
    @classmethod
    def _seed_list(cls, seeds: Any) -> Any:
        if seeds is None:
            return None
        if not (isinstance(seeds, list) and seeds and all(
                isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in seeds)):
            raise schema_error(f"{{where}}: expected a non-empty list of integers >= 0 "
                               f"(got {seeds!r})")
        return seeds


NonEmpty = Annotated[list[Any], Field(min_length=1)]


class RunDocument(Params):
    """A whole run configuration, as written."""

    name: str = "run"
    description: str | None = None
    camera: CameraDefaults = CameraDefaults()
    sequences: Annotated[list[SequenceEntry], Field(min_length=1)]
    segmenters: Annotated[list[PluginEntry], Field(min_length=1)]
    models: Annotated[list[PluginEntry], Field(min_length=1)]
    policies: list[PluginEntry] = []
    metrics: MetricsOptions = MetricsOptions()
    output: OutputOptions = OutputOptions()
    run: RunOptions = RunOptions()

    @field_validator("name", mode="before")
    @classmethod
    def _safe_name(cls, name: Any) -> Any:
        if not (isinstance(name, str) and NAME.fullmatch(name)):
            raise schema_error("'{where}' must be a word of 1-80 letters, digits, '.', '-', "
                               f"'_' (got {name!r})")
        return name

    @field_validator("camera", "metrics", "output", "run", mode="before")
    @classmethod
    def _none_is_default(cls, value: Any) -> Any:
        return {} if value is None else value


def _expand(value: Any, base: Path | None) -> Any:
    if isinstance(value, str):
        return _ENV.sub(lambda m: str(data_dir(base) if m.group(1) == "TTCBENCH_DATA"
                                      else data_cache_dir()), value)
    if isinstance(value, list):
        return [_expand(v, base) for v in value]
    if isinstance(value, dict):
        return {k: _expand(v, base) for k, v in value.items()}
    return value


def prepare(data: Any, base: Path | None = None) -> dict[str, Any]:
    """The document as validated: ``x-`` keys dropped, plain data, ``${TTCBENCH_DATA}`` expanded.

    Plain data (:func:`~ttcbench._run.canonical.canonical`): what ``run.json`` can record and
    read back as it is, refused here otherwise, before any work.
    """
    if not isinstance(data, dict):
        raise ConfigError("a config must be a mapping with keys "
                          f"{', '.join(RunDocument.model_fields)} (got {type(data).__name__})")
    # keys starting with "x-" hold YAML anchors for reuse (as in docker-compose files)
    kept = {k: v for k, v in data.items() if not (isinstance(k, str) and k.startswith("x-"))}
    expanded: dict[str, Any] = _expand(canonical(kept), base)
    return expanded


def validate_document(data: Any) -> RunDocument:
    """Check a YAML document against the schema (raises :class:`ConfigError`)."""
    data = prepare(data)
    try:
        return RunDocument.model_validate(data)
    except pydantic.ValidationError as exc:
        raise ConfigError(format_validation_error(exc, RunDocument, sections=True)) from None
