"""Resolution of a run configuration against the installed plugins.

:func:`~ttcbench._run.schema.validate_document` checks the document's shape; :func:`resolve`
then looks every plugin up, validates its parameters, builds the sources (which check their
files) and every segmenter against every sequence's target, so that errors come before any
work. Every error is a :class:`~ttcbench.ConfigError` naming the key path at fault.
"""

from __future__ import annotations

import contextlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, Generic, TypeVar, cast

from ttcbench._api.contract import build_plugin
from ttcbench._api.host import PluginHost
from ttcbench._api.interfaces import Plugin, Policy, Segmenter, SizeModel, Source
from ttcbench._api.params import validate_params
from ttcbench._api.suggest import did_you_mean
from ttcbench._api.values import Target
from ttcbench._cell import CellMeta
from ttcbench._process.isolated import IsolatedError, call_isolated
from ttcbench._run.broken import BrokenSource
from ttcbench._run.every import EveryNth
from ttcbench._run.schema import (
    CellLimit,
    OutputOptions,
    PluginEntry,
    RunDocument,
    RunOptions,
    SequenceEntry,
    prepare,
    validate_document,
)
from ttcbench._run.select import Selection, add_plugins, apply_overrides, select
from ttcbench._run.source_setup import built_source, setup_timeout
from ttcbench._score.metrics import MetricsOptions
from ttcbench._yaml import MAX_NODES, load_yaml
from ttcbench.errors import ConfigError, PluginError

__all__ = ["PluginSpec", "RunConfig", "SequenceSpec", "load_config", "parse_config", "plugin_spec",
           "read_yaml", "resolve"]

P = TypeVar("P", bound=Plugin)


@dataclass(frozen=True)
class PluginSpec(Generic[P]):
    """One configured plugin: its class, validated parameters, label and provenance.

    ``label`` tells repeated plugins apart in tables (``inverse-kalman(motion=ca)``).
    """

    label: str
    cls: type[P]
    params: dict[str, Any]
    distribution: str
    version: str

    @property
    def name(self) -> str:
        """The plugin's registered name."""
        return self.cls.name

    @property
    def kind(self) -> str:
        """The plugin kind (``segmenter``, ``model``, ``source``)."""
        return self.cls.kind

    def build(self, *args: Any, **kwargs: Any) -> P:
        """An instance with these parameters (a ValueError becomes a ParamError)."""
        return build_plugin(lambda: self.cls(*args, **kwargs, **self.params), self.kind,
                            self.label)


@dataclass
class SequenceSpec:
    """One configured sequence: its source instance, effective target and metadata."""

    name: str
    source: Source
    target: Target
    source_spec: PluginSpec[Source]
    meta: CellMeta
    #: the index of the ``sequences`` entry it comes from (an entry with seeds gives several)
    entry: int = 0


@dataclass
class RunConfig:
    """A validated run configuration, resolved against the installed plugins."""

    name: str
    sequences: list[SequenceSpec]
    segmenters: list[PluginSpec[Segmenter]]
    models: list[PluginSpec[SizeModel]]
    metrics: MetricsOptions
    output: OutputOptions
    run: RunOptions = field(default_factory=RunOptions)
    policies: list[PluginSpec[Policy]] = field(default_factory=list)
    path: Path | None = None
    raw: dict[str, Any] = field(default_factory=dict)
    #: (segmenter label, model label) -> the model as tuned for that segmenter (--params)
    pair_models: dict[tuple[str, str], PluginSpec[SizeModel]] = field(default_factory=dict)
    #: the cells' time limit: ``run.cell_timeout_s``, or the override the config was loaded
    #: with (``--cell-timeout``; not part of the config as written, so ``--resume`` may raise it)
    cell_limit: CellLimit = "auto"


#: a config larger than this, or expanding (through YAML aliases) to more nodes, is refused
MAX_CONFIG_BYTES, MAX_CONFIG_NODES = 10_000_000, MAX_NODES


def read_yaml(path: Path) -> Any:
    """Parse a YAML file with the safe loader; errors name the file, line and column.

    Refused with one line: a file over ``MAX_CONFIG_BYTES``, a document that YAML aliases
    expand to more than ``MAX_CONFIG_NODES`` nodes (an alias bomb), a duplicate key.
    """
    try:
        size = path.stat().st_size
        if size > MAX_CONFIG_BYTES:
            raise ConfigError(f"config '{path}' is {size} bytes; at most {MAX_CONFIG_BYTES}")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config '{path}' is not UTF-8 text ({exc.reason} at byte "
                          f"{exc.start})") from None
    except OSError as exc:
        raise ConfigError(f"cannot read config '{path}': {exc.strerror or exc}") from None
    return load_yaml(text, str(path), ConfigError)


def load_config(path: str | Path, host: PluginHost, overrides: Sequence[str] = (),
                selection: Selection | None = None, cell_timeout_s: CellLimit | None = None,
                additions: Mapping[str, Sequence[dict[str, Any]]] | None = None) -> RunConfig:
    """Read, validate and resolve the YAML config at ``path``.

    ``overrides`` are ``KEY.PATH=VALUE`` edits applied before validation
    (:func:`~ttcbench._run.select.apply_overrides`); ``additions`` plugin entries appended to
    the config's ``models`` or ``segmenters`` after them (``--add-models``); ``selection``
    keeps the items it matches before the checks that pair segmenters with sequences (a
    segmenter left out is not asked whether it can measure a sequence).
    """
    path = Path(path)
    data = apply_overrides(read_yaml(path), overrides)
    for kind, entries in (additions or {}).items():
        data = add_plugins(data, kind, entries)
    config = parse_config(data, host, base_dir=path.parent, selection=selection,
                          cell_timeout_s=cell_timeout_s)
    config.path = path
    return config


def parse_config(data: Any, host: PluginHost, base_dir: Path = Path("."),
                 selection: Selection | None = None, cell_timeout_s: CellLimit | None = None
                 ) -> RunConfig:
    """Validate a config already parsed from YAML and resolve it (see :func:`resolve`)."""
    raw = prepare(data, base_dir)
    return resolve(validate_document(raw), host, base_dir, raw=raw, selection=selection,
                   cell_timeout_s=cell_timeout_s)


def plugin_spec(host: PluginHost, kind: str, name: str, params: dict[str, Any], where: str,
                label: str | None = None) -> PluginSpec[Any]:
    """A configured plugin: looked up, its parameters validated (errors name ``where``)."""
    try:
        info = host.get(kind, name)
    except PluginError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    validated = validate_params(info.cls.Params, params, where=f"{where}.{name}")
    return PluginSpec(label or name, info.cls, validated.model_dump(mode="json"),
                      info.distribution, info.version)


def _plugin_list(entries: Sequence[PluginEntry], kind: str, key: str,
                 host: PluginHost) -> list[PluginSpec[Any]]:
    specs = [plugin_spec(host, kind, e.name, e.params, f"{key}[{i}]")
             for i, e in enumerate(entries)]
    return _label(specs)


def _label(specs: list[PluginSpec[Any]]) -> list[PluginSpec[Any]]:
    """Give repeated plugins distinct labels from the parameters that differ from defaults."""
    names = [s.name for s in specs]
    out: list[PluginSpec[Any]] = []
    seen: set[str] = set()
    for s in specs:
        label = s.name
        if names.count(s.name) > 1:
            defaults = s.cls.Params().model_dump(mode="json")
            diff = [f"{k}={v}" for k, v in s.params.items() if defaults.get(k) != v]
            label = f"{s.name}({','.join(diff)})" if diff else s.name
        if label in seen:
            raise ConfigError(f"the {s.kind} entry '{label}' is listed twice with the same "
                              "parameters")
        seen.add(label)
        out.append(PluginSpec(label, s.cls, s.params, s.distribution, s.version))
    return out


def _source_key(entry: SequenceEntry, where: str, host: PluginHost) -> tuple[str, dict[str, Any]]:
    if len(entry.source) != 1:
        sources = ", ".join(host.names("source"))
        found = ", ".join(map(str, entry.source)) or "none"
        hint = "".join(did_you_mean(str(k), host.names("source")) for k in entry.source)
        raise ConfigError(f"{where}: expected exactly one source key ({sources}); "
                          f"found: {found}{hint}")
    (name, params), = entry.source.items()
    if params is not None and not isinstance(params, dict):
        raise ConfigError(f"{where}.{name}: parameters must be a mapping "
                          f"(got {type(params).__name__})")
    return str(name), dict(params or {})


def _sequences(entry: SequenceEntry, i: int, host: PluginHost, doc: RunDocument,
               base_dir: Path, limit: float | None) -> list[SequenceSpec]:
    """The sequences of one entry: one, or one per seed (named ``<name>-s<seed>``)."""
    where = f"sequences[{i}]"
    src_name, params = _source_key(entry, where, host)
    name = entry.name if entry.name is not None else f"{src_name}-{i}"
    if entry.seeds is None:
        specs = [_sequence(name, name, None, src_name, params, entry, where, host, doc,
                           base_dir, limit)]
    else:
        specs = [_sequence(f"{name}-s{seed}", name, seed, src_name, {**params, "seed": seed},
                           entry, where, host, doc, base_dir, limit) for seed in entry.seeds]
    for spec in specs:
        spec.entry = i
    return specs


def _sequence(name: str, scenario: str, seed: int | None, src_name: str,
              params: dict[str, Any], entry: SequenceEntry, where: str, host: PluginHost,
              doc: RunDocument, base_dir: Path, limit: float | None) -> SequenceSpec:
    try:
        cls = host.get("source", src_name).cls
    except PluginError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    for key in ("focal_px", "fps"):
        default = getattr(doc.camera, key)
        if key in cls.Params.model_fields and key not in params and default is not None:
            params[key] = default
    spec: PluginSpec[Source] = plugin_spec(host, "source", src_name, params, where, label=name)
    built = built_source(partial(spec.build, base_dir=base_dir), src_name, where, limit)
    source, own, fps = built.source, built.target, built.fps
    if entry.every > 1 and not isinstance(source, BrokenSource):
        source, fps = cast(Source, EveryNth(source, entry.every)), fps / entry.every
    target = entry.target
    detections = target.detections if target and target.detections else own.detections
    if detections is not None:
        detections = str((base_dir / detections).resolve())
    eff = Target(color=target.color if target and target.color is not None else own.color,
                 roi=target.roi if target and target.roi is not None else own.roi,
                 detections=detections)
    return SequenceSpec(name, source, eff, spec,
                        CellMeta(fps=fps, scenario=scenario, seed=seed,
                                 split=entry.split_of(seed)))


def _builds(policy: PluginSpec[Policy]) -> None:
    """Build ``policy`` (in a child process: it may do anything); its object stays there."""
    policy.build(30.0)


def _check_segmenters(config: RunConfig, timeout_s: float) -> None:
    """Build every segmenter against every sequence's target, so errors come before work.

    Each segmenter is built in a child process of its own (:func:`call_isolated`): its own
    checks (a :class:`~ttcbench.ConfigError`) are the user's to fix, exit 2; anything else it
    does (raise, exit, die, hang) is a fault of the plugin, and its cells fail with that line
    when the job builds it again. ``timeout_s``: the cells' limit where it is a number (a
    constructor that hangs is held no longer than its cells would be), else 60 s.
    """
    for j, seg in enumerate(config.segmenters):
        with contextlib.suppress(IsolatedError):  # not its parameters: its cells fail later
            call_isolated(partial(_builds_on, seg, j, config.sequences), timeout_s=timeout_s,
                          what=f"segmenter '{seg.label}'", passes=(ConfigError,))


def _builds_on(seg: PluginSpec[Segmenter], j: int, sequences: list[SequenceSpec]) -> None:
    """Build ``seg`` (the ``j``-th segmenter) on each sequence's target."""
    for seq in sequences:
        try:
            seg.build(target=seq.target)
        except ConfigError as exc:
            raise ConfigError(f"segmenters[{j}] on sequence '{seq.name}': {exc}") from None
        except Exception:  # a fault, not its checks: the next sequence may still be refused
            continue


def resolve(doc: RunDocument, host: PluginHost, base_dir: Path = Path("."),
            raw: dict[str, Any] | None = None, selection: Selection | None = None,
            cell_timeout_s: CellLimit | None = None) -> RunConfig:
    """Build the run a validated document describes, against the installed plugins.

    ``raw`` is the document as written (recorded in ``run.json``); ``selection`` the items
    kept (:func:`~ttcbench._run.select.select`), before the policies and segmenters check
    their parameters against the run; ``cell_timeout_s`` the run's cell limit (None: the
    document's), which also sets the sources' set-up limit
    (:func:`~ttcbench._run.source_setup.setup_timeout`) and the segmenters' build check.
    """
    cell_limit = doc.run.cell_timeout_s if cell_timeout_s is None else cell_timeout_s
    limit = setup_timeout(cell_limit)
    sequences = [s for i, e in enumerate(doc.sequences)
                 for s in _sequences(e, i, host, doc, base_dir, limit)]
    names = [s.name for s in sequences]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"sequence names must be unique; repeated: {', '.join(dup)}")
    config = RunConfig(
        name=doc.name, sequences=sequences,
        segmenters=_plugin_list(doc.segmenters, "segmenter", "segmenters", host),
        models=_plugin_list(doc.models, "model", "models", host),
        metrics=doc.metrics, output=doc.output, run=doc.run,
        policies=_plugin_list(doc.policies, "policy", "policies", host), cell_limit=cell_limit,
        raw=raw if raw is not None else doc.model_dump(mode="json", exclude_defaults=True))
    _check_filter_figures(config)  # before the selection drops the figures it leaves out
    config = cast(RunConfig, select(config, selection or Selection()))
    for i, policy in enumerate(config.policies):  # its own checks, before any work
        try:
            call_isolated(partial(_builds, policy), timeout_s=60.0,
                          what=f"policy '{policy.label}'", passes=(ConfigError,))
        except ConfigError as exc:
            raise ConfigError(f"policies[{i}]: {exc}") from None
        except IsolatedError:
            pass  # not its parameters: its rows fail, with this line, when it is run
    _check_segmenters(config, 60.0 if isinstance(cell_limit, str) else float(cell_limit))
    return config


def _check_filter_figures(config: RunConfig) -> None:
    """``output.filter_figures`` must name configured labels."""
    segs, models = [s.label for s in config.segmenters], [m.label for m in config.models]
    for i, fig in enumerate(config.output.filter_figures):
        for key, value, known in (("segmenter", fig.segmenter, segs),
                                  ("model", fig.model, models)):
            if value not in known:
                raise ConfigError(f"output.filter_figures[{i}].{key}: '{value}' is not a "
                                  f"configured {key} label (labels: {', '.join(known)})")
