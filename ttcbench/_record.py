"""``run.json`` as one typed value: what produced a run or a merged board.

:class:`RunRecord` is the only shape ``run.json`` has. The runner (through
:func:`ttcbench._run.provenance.provenance`) and ``ttcbench leaderboard`` build it; every
reader (``report``, ``compare``, ``leaderboard``, ``recommend``, ``bench``, ``report.html``)
reads its attributes. A record of another format, or with a key it does not know, is refused
with one line naming the field (exit 2): an old run is rebuilt by running its config again.

This module is a leaf: it imports no other part of ttcbench but the errors.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Final, Literal

import pydantic
from pydantic import BaseModel, ConfigDict, Field

from ttcbench.errors import DataError

__all__ = ["RECORD_FORMAT", "ExecutorInfo", "Failure", "Machine", "PluginEntry", "RunRecord",
           "SequenceEntry", "TargetSpec", "read_record"]

#: the format of ``run.json``; a reader refuses any other
RECORD_FORMAT: Final = 2


class _Strict(BaseModel):
    # nan and inf stay numbers in run.json (NaN, Infinity), so a record reads back as written
    model_config = ConfigDict(extra="forbid", frozen=True, ser_json_inf_nan="constants")


class PluginEntry(_Strict):
    """A configured plugin: its name, the label it has in the tables, its parameters."""

    plugin: str | None = None  # None: a row whose run recorded no plugin (predictions only)
    label: str
    params: dict[str, Any] = Field(default_factory=dict)
    distribution: str | None = None
    version: str | None = None


class TargetSpec(_Strict):
    """A sequence's target: what the config's ``target`` accepts and what ``run.json`` records.

    One type for both, so that every target a config or a source gives round-trips through
    the record (a second, hand-written type once refused a custom colour after all the cells
    had run). A source's own :class:`~ttcbench.Target` is checked against it when the run is
    set up: one that does not fit fails that source's sequences only.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False,
                              ser_json_inf_nan="constants")

    color: str | dict[str, Any] | None = Field(
        None, description="a colour name or a mapping the segmenters read (e.g. {ranges: ...})")
    roi: tuple[int, int, pydantic.PositiveInt, pydantic.PositiveInt] | None = Field(
        None, description="the obstacle's box in the first frame: x, y, w, h in pixels")
    detections: str | None = Field(None, description="per-frame boxes of an external "
                                   "detector (MOT Challenge or plain CSV), relative to the config")


class SequenceEntry(PluginEntry):
    """A sequence: its source plugin entry plus its name, scenario, seed, split, rate, target."""

    name: str
    scenario: str
    seed: int | None = None
    split: Literal["dev", "test"] = "test"
    fps: float | None = None
    target: TargetSpec = Field(default_factory=TargetSpec)


class Failure(_Strict):
    """A segmenter x model whose cells failed, with the status its rows carry."""

    segmenter: str
    model: str
    status: str


class Machine(_Strict):
    """Where a run ran."""

    platform: str
    cpu: str
    cores: int
    workers: int


class ExecutorInfo(_Strict):
    """How a run executed its jobs."""

    kind: str
    workers: int
    resume: bool
    cached_measurements: bool


class RunRecord(_Strict):
    """What produced a run folder's tables (``run.json``).

    Non-finite numbers in the config and parameters stay numbers (``NaN``, ``Infinity`` in
    the file, as Python's ``json`` reads them), not ``null``: a record read back equals the
    one written.
    """

    format: Literal[2] = RECORD_FORMAT
    name: str
    description: str = ""
    created: str = ""
    config: dict[str, Any] = Field(default_factory=dict)
    sequences: list[SequenceEntry] = Field(default_factory=list)
    segmenters: list[PluginEntry] = Field(default_factory=list)
    models: list[PluginEntry] = Field(default_factory=list)
    policies: list[PluginEntry] = Field(default_factory=list)
    #: "segmenter/model" -> the model's parameters on that segmenter (``--params``)
    pair_params: dict[str, dict[str, Any]] = Field(default_factory=dict)
    metrics: dict[str, Any] = Field(default_factory=dict)
    seeds: dict[str, int] = Field(default_factory=dict)
    versions: dict[str, str | None] = Field(default_factory=dict)
    git_revision: str | None = None
    machine: Machine | None = None
    timings_s: dict[str, float] = Field(default_factory=dict)
    executor: ExecutorInfo | None = None
    notes: list[str] = Field(default_factory=list)
    ranked_by: str
    failed: list[Failure] = Field(default_factory=list)
    merged_from: list[str] | None = None

    def failures(self) -> dict[tuple[str, str], str]:
        """The status of each segmenter x model whose cells failed."""
        return {(f.segmenter, f.model): f.status for f in self.failed}

    def sequence(self, name: str) -> SequenceEntry | None:
        """The entry of sequence ``name`` (None when the record has none)."""
        return next((s for s in self.sequences if s.name == name), None)

    def plots(self) -> str:
        """The run's ``output.plots`` setting (``all`` when its config says none)."""
        output = self.config.get("output")
        value = output.get("plots", "all") if isinstance(output, dict) else "all"
        return str(value or "all")

    def to_json(self) -> dict[str, Any]:
        """The record as JSON data, in field order (``merged_from`` only for a merged board)."""
        data = self.model_dump(mode="json")
        if self.merged_from is None:
            del data["merged_from"]
        return data


def _where(exc: pydantic.ValidationError) -> str:
    err = exc.errors()[0]
    loc = ".".join(str(p) for p in err["loc"]) or "(top level)"
    if err["type"] == "extra_forbidden":
        return f"unknown key '{loc}'"
    if err["type"] == "missing":
        return f"missing key '{loc}'"
    if loc == "format":
        return (f"format {err.get('input')!r}, this ttcbench reads format {RECORD_FORMAT} "
                "(run the config again to rebuild the run)")
    return f"'{loc}': {err['msg']}"


def read_record(path: Path) -> RunRecord:
    """``path`` (a ``run.json``) as a :class:`RunRecord`; :class:`DataError` if it is none."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise DataError(f"cannot read '{path}': {exc}") from None
    if not isinstance(data, dict):
        raise DataError(f"'{path}' is not a run record (expected a JSON object)")
    if "format" not in data:
        raise DataError(f"'{path}' is not a run record of this ttcbench (no 'format'; it "
                        f"reads format {RECORD_FORMAT}: run the config again to rebuild the "
                        "run)")
    try:
        return RunRecord.model_validate(data)
    except pydantic.ValidationError as exc:
        raise DataError(f"'{path}' is not a run record of this ttcbench: "
                        f"{_where(exc)}") from None
