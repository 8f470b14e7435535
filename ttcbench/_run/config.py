"""Run configuration: YAML loading, strict validation and resolution against the plugins.

Layout of a config file::

    name: paper
    camera: {focal_px: 500, fps: 30}      # defaults for sources that lack them
    sequences:
      - name: red-cylinder
        synthetic: {frames: 210, obstacle: {shape: cylinder, color: red}}
        target: {color: red, roi: [0, 0, 640, 480]}   # optional, overrides the source's
        seeds: [1, 2, 3]                    # optional: one sequence per seed, named <name>-s<seed>
    segmenters: [{color: {}}]
    models: [scalar-kalman, {scalar-kalman: {process_std: 0.05}}]
    metrics: {horizon_frames: 300}
    output: {dir: results/paper}

Every error is a :class:`~ttcbench.errors.ConfigError` naming the key path at fault. Strings
may use ``${TTCBENCH_DATA}``, the shared data folder (default ``../shared/data``). Top-level
keys starting with ``x-`` are ignored, so they can hold YAML anchors (``&scene``, then
``<<: *scene``).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import pydantic
import yaml
from pydantic import Field, field_validator

from ttcbench._api.host import PluginHost, PluginInfo
from ttcbench._api.interfaces import Source
from ttcbench._api.params import Params, validate_params
from ttcbench._api.suggest import did_you_mean
from ttcbench._api.values import Target
from ttcbench._score.metrics import METRIC_NAMES
from ttcbench.errors import ConfigError, DataError, PluginError

__all__ = ["MetricsOptions", "OutputOptions", "PluginSpec", "RunConfig", "SequenceSpec",
           "data_dir", "load_config", "parse_config"]

_TOP_KEYS = ("name", "description", "camera", "sequences", "segmenters", "models", "metrics",
             "output")
_ENV = re.compile(r"\$\{(TTCBENCH_DATA)\}")
#: names of runs and sequences: they become file names, so no separators or leading dots
_NAME = re.compile(r"^[A-Za-z0-9][\w.-]*$")


def data_dir() -> Path:
    """The shared data folder: ``$TTCBENCH_DATA``, else ``../shared/data`` from the cwd."""
    return Path(os.environ.get("TTCBENCH_DATA") or "../shared/data").resolve()


class CameraDefaults(Params):
    """Camera values for sources that do not set their own."""

    focal_px: float | None = Field(None, gt=0)
    fps: float | None = Field(None, gt=0)


class MetricsOptions(Params):
    """How forecasts are scored and ranked."""

    horizon_frames: int = Field(300, ge=1, le=100_000,
                                description="longest forecast searched for a contact")
    convergence_rte: float = Field(0.10, gt=0, lt=1, description="RTE that counts as converged")
    warmup_frames: int = Field(10, ge=0, description="frames ignored by the invalid-output rate")
    warn_ttc_s: float = Field(2.0, gt=0, description="warn when the predicted TTC is below")
    warn_min_lead_s: float = Field(1.0, ge=0, description="a warning must come this early")
    warn_on: Literal["ttc", "contact"] = Field(
        "ttc", description="warn on the predicted TTC or on the time to the forecast contact")
    rank_by: str = Field("rte_median_1_3s", description="leaderboard metric to rank by")

    @field_validator("rank_by")
    @classmethod
    def _known_metric(cls, name: str) -> str:
        if name not in METRIC_NAMES:
            raise ValueError(f"unknown metric '{name}'{did_you_mean(name, METRIC_NAMES)}; "
                             f"expected one of: {', '.join(METRIC_NAMES)}")
        return name


class OutputOptions(Params):
    """Where results go."""

    dir: str | None = Field(None, description="output folder; --out overrides it")
    plots: Literal["all", "summary", "none"] = Field(
        "all", description="all plots, only the summary charts, or none (--no-plots)")


class TargetSpec(Params):
    """A sequence's target description."""

    color: str | dict[str, Any] | None = None
    roi: tuple[int, int, pydantic.PositiveInt, pydantic.PositiveInt] | None = None


@dataclass(frozen=True)
class PluginSpec:
    """One configured segmenter or model: plugin, validated parameters, display label."""

    kind: str
    name: str
    label: str
    params: dict[str, Any]
    info: PluginInfo


@dataclass
class SequenceSpec:
    """One configured sequence: its source instance and effective target."""

    name: str
    source: Source
    target: Target
    source_spec: PluginSpec


@dataclass
class RunConfig:
    """A validated run configuration, resolved against the installed plugins."""

    name: str
    sequences: list[SequenceSpec]
    segmenters: list[PluginSpec]
    models: list[PluginSpec]
    metrics: MetricsOptions
    output: OutputOptions
    path: Path | None = None
    raw: dict[str, Any] = field(default_factory=dict)


def _expand(value: Any) -> Any:
    if isinstance(value, str):
        return _ENV.sub(lambda _: str(data_dir()), value)
    if isinstance(value, list):
        return [_expand(v) for v in value]
    if isinstance(value, dict):
        return {k: _expand(v) for k, v in value.items()}
    return value


def _read_yaml(path: Path) -> Any:
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"cannot read config '{path}': {exc.strerror or exc}") from None
    try:
        return yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        raise ConfigError(f"{where}: YAML syntax error: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: YAML error: {exc}") from None


def load_config(path: str | Path, host: PluginHost) -> RunConfig:
    """Read, validate and resolve the YAML config at ``path``."""
    path = Path(path)
    config = parse_config(_read_yaml(path), host, base_dir=path.parent)
    config.path = path
    return config


def _options(cls: type[Params], data: Any, where: str) -> Any:
    return validate_params(cls, data, where=where)


def _entry(item: Any, where: str) -> tuple[str, dict[str, Any]]:
    if isinstance(item, str):
        return item, {}
    if isinstance(item, dict) and len(item) == 1:
        (name, params), = item.items()
        if params is None:
            params = {}
        if not isinstance(params, dict):
            raise ConfigError(f"{where}.{name}: parameters must be a mapping "
                              f"(got {type(params).__name__})")
        return str(name), params
    raise ConfigError(f"{where}: expected a plugin name or a one-key mapping "
                      f"{{plugin-name: {{params}}}} (got {item!r})")


def _plugin(host: PluginHost, kind: str, name: str, params: dict[str, Any],
            where: str) -> tuple[PluginInfo, dict[str, Any]]:
    try:
        info = host.get(kind, name)
    except PluginError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    validated = validate_params(info.cls.Params, params, where=f"{where}.{name}")
    return info, validated.model_dump(mode="json")


def _plugin_list(data: Any, kind: str, key: str, host: PluginHost) -> list[PluginSpec]:
    if not isinstance(data, list) or not data:
        raise ConfigError(f"'{key}' must be a non-empty list of plugin entries "
                          f"(got {data!r})")
    specs: list[PluginSpec] = []
    for i, item in enumerate(data):
        name, params = _entry(item, f"{key}[{i}]")
        info, validated = _plugin(host, kind, name, params, f"{key}[{i}]")
        specs.append(PluginSpec(kind, name, name, validated, info))
    return _label(specs)


def _label(specs: list[PluginSpec]) -> list[PluginSpec]:
    """Give repeated plugins distinct labels from the parameters that differ from defaults."""
    counts: dict[str, int] = {}
    for s in specs:
        counts[s.name] = counts.get(s.name, 0) + 1
    out: list[PluginSpec] = []
    seen: set[str] = set()
    for s in specs:
        label = s.name
        if counts[s.name] > 1:
            defaults = s.info.cls.Params().model_dump(mode="json")
            diff = [f"{k}={v}" for k, v in s.params.items() if defaults.get(k) != v]
            label = f"{s.name}({','.join(diff)})" if diff else s.name
        if label in seen:
            raise ConfigError(f"the {s.kind} entry '{label}' is listed twice with the same "
                              "parameters")
        seen.add(label)
        out.append(PluginSpec(s.kind, s.name, label, s.params, s.info))
    return out


def _sequence(item: Any, i: int, host: PluginHost, camera: CameraDefaults,
              base_dir: Path) -> SequenceSpec:
    where = f"sequences[{i}]"
    if not isinstance(item, dict):
        raise ConfigError(f"{where}: expected a mapping with 'name' and a source key "
                          f"(got {item!r})")
    item = dict(item)
    name = item.pop("name", None)
    target_data = item.pop("target", None)
    if len(item) != 1:
        sources = ", ".join(host.names("source"))
        found = ", ".join(item) or "none"
        hint = "".join(did_you_mean(k, host.names("source")) for k in item)
        raise ConfigError(f"{where}: expected exactly one source key ({sources}); "
                          f"found: {found}{hint}")
    (src_name, params), = item.items()
    params = dict(params or {})
    info, _ = _plugin(host, "source", src_name, params, where)
    for key in ("focal_px", "fps"):
        default = getattr(camera, key)
        if key in info.cls.Params.model_fields and key not in params and default is not None:
            params[key] = default
    _, validated = _plugin(host, "source", src_name, params, where)
    try:
        source = info.cls(base_dir=base_dir, **validated)
    except DataError as exc:
        raise ConfigError(f"{where}.{src_name}: {exc}") from None
    target = _options(TargetSpec, target_data, f"{where}.target")
    src_target = source.target  # type: ignore[attr-defined]
    eff = Target(color=target.color if target.color is not None else src_target.color,
                 roi=target.roi if target.roi is not None else src_target.roi)
    label = str(name) if name is not None else f"{src_name}-{i}"
    if not _NAME.match(label):
        raise ConfigError(f"{where}.name: must be letters, digits, '.', '-', '_' and start "
                          f"with a letter or digit (got {label!r})")
    spec = PluginSpec("source", src_name, label, validated, info)
    return SequenceSpec(label, source, eff, spec)  # type: ignore[arg-type]


def _with_seeds(item: Any, i: int) -> list[Any]:
    """Expand ``seeds: [1, 2]`` into one sequence per seed, named ``<name>-s<seed>``."""
    if not isinstance(item, dict) or "seeds" not in item:
        return [item]
    item = dict(item)
    seeds = item.pop("seeds")
    where = f"sequences[{i}].seeds"
    if not (isinstance(seeds, list) and seeds and all(isinstance(x, int) and x >= 0
                                                      for x in seeds)):
        raise ConfigError(f"{where}: expected a non-empty list of integers >= 0 (got {seeds!r})")
    keys = [k for k in item if k not in ("name", "target")]
    if len(keys) != 1 or not isinstance(item[keys[0]], dict):
        raise ConfigError(f"{where}: needs exactly one source mapping beside it")
    name = item.get("name", f"{keys[0]}-{i}")
    return [{**item, "name": f"{name}-s{seed}", keys[0]: {**item[keys[0]], "seed": seed}}
            for seed in seeds]


def _check_segmenters(config: RunConfig) -> None:
    """Build every segmenter against every sequence's target, so errors come before work."""
    for seq in config.sequences:
        for j, seg in enumerate(config.segmenters):
            try:
                seg.info.cls(target=seq.target, **seg.params)
            except ConfigError as exc:
                raise ConfigError(f"segmenters[{j}] on sequence '{seq.name}': {exc}") from None


def parse_config(data: Any, host: PluginHost, base_dir: Path = Path(".")) -> RunConfig:
    """Validate a config already parsed from YAML (see the module docstring)."""
    if not isinstance(data, dict):
        raise ConfigError(f"a config must be a mapping with keys {', '.join(_TOP_KEYS)} "
                          f"(got {type(data).__name__})")
    # keys starting with "x-" hold YAML anchors for reuse (as in docker-compose files)
    data = _expand({k: v for k, v in data.items() if not str(k).startswith("x-")})
    for key in data:
        if key not in _TOP_KEYS:
            raise ConfigError(f"unknown key '{key}'{did_you_mean(str(key), _TOP_KEYS)}; "
                              f"expected one of: {', '.join(_TOP_KEYS)}")
    for key in ("sequences", "segmenters", "models"):
        if key not in data:
            raise ConfigError(f"missing required key '{key}'")
    name = data.get("name", "run")
    if not isinstance(name, str) or not _NAME.match(name):
        raise ConfigError(f"'name' must be a word of letters, digits, '.', '-', '_' "
                          f"(got {name!r})")
    camera = _options(CameraDefaults, data.get("camera"), "camera")
    seqs = data["sequences"]
    if not isinstance(seqs, list) or not seqs:
        raise ConfigError(f"'sequences' must be a non-empty list (got {seqs!r})")
    sequences = [_sequence(entry, i, host, camera, base_dir)
                 for i, item in enumerate(seqs) for entry in _with_seeds(item, i)]
    names = [s.name for s in sequences]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"sequence names must be unique; repeated: {', '.join(dup)}")
    config = RunConfig(
        name=name, sequences=sequences,
        segmenters=_plugin_list(data["segmenters"], "segmenter", "segmenters", host),
        models=_plugin_list(data["models"], "model", "models", host),
        metrics=_options(MetricsOptions, data.get("metrics"), "metrics"),
        output=_options(OutputOptions, data.get("output"), "output"), raw=data)
    _check_segmenters(config)
    return config
