"""``ttcbench run CONFIG --params tuned.yaml``: a config's plugins with tuned parameters.

``tuned.yaml`` (written by ``ttcbench tune``) holds parameters by segmenter label and by
``segmenter/model`` pair. Each segmenter of the config named there gets its parameters; each
pair named there runs its model with the pair's own (the model keeps its label: tables name
the pair as before, ``run.json`` records the parameters each pair ran with). A label the config
does not have is an error naming the labels it has.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, Literal

import pydantic

from ttcbench._api.params import format_validation_error, validate_params
from ttcbench._api.suggest import did_you_mean
from ttcbench._run.resolve import PluginSpec, RunConfig, read_yaml
from ttcbench.errors import ConfigError

__all__ = ["TunedDocument", "apply_tuned", "with_params"]


class TunedDocument(pydantic.BaseModel):
    """The shape of ``tuned.yaml``."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True)

    format: Literal[1]
    suite: str
    metric: str
    segmenters: dict[str, dict[str, Any]] = {}
    models: dict[str, dict[str, Any]] = {}


def with_params(spec: PluginSpec[Any], params: dict[str, Any],
                where: str | None = None) -> PluginSpec[Any]:
    """``spec`` with ``params`` over its own, validated as a config's would be."""
    valid = validate_params(spec.cls.Params, {**spec.params, **params},
                            where=where or f"tuned {spec.label}")
    return replace(spec, params=valid.model_dump(mode="json"))


def read_tuned(path: Path) -> TunedDocument:
    """``path`` as a :class:`TunedDocument` (:class:`ConfigError` naming the key if not)."""
    data = read_yaml(path)
    try:
        return TunedDocument.model_validate(data)
    except pydantic.ValidationError as exc:
        raise ConfigError(f"--params '{path}': "
                          f"{format_validation_error(exc, TunedDocument)}") from None


def apply_tuned(config: RunConfig, path: Path) -> RunConfig:
    """``config`` with the parameters of ``path`` (a ``tuned.yaml``)."""
    doc = read_tuned(path)
    segs = {s.label: s for s in config.segmenters}
    models = {m.label: m for m in config.models}
    for label in doc.segmenters:
        if label not in segs:
            raise ConfigError(f"--params '{path}': segmenter '{label}' is not in the config "
                              f"(its segmenters: {', '.join(segs)}){did_you_mean(label, segs)}")
    tuned_segs = [with_params(s, doc.segmenters[s.label], f"--params {path}: {s.label}")
                  if s.label in doc.segmenters else s for s in config.segmenters]
    pair_models = dict(config.pair_models)
    for key, params in doc.models.items():
        seg, _, model = key.partition("/")
        if seg not in segs or model not in models:
            pairs = [f"{s}/{m}" for s in segs for m in models]
            raise ConfigError(f"--params '{path}': pair '{key}' is not in the config"
                              f"{did_you_mean(key, pairs)}")
        pair_models[(seg, model)] = with_params(models[model], params,
                                                f"--params {path}: {key}")
    return replace(config, segmenters=tuned_segs, pair_models=pair_models)
