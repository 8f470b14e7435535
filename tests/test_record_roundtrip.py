"""Every config the schema accepts round-trips through ``run.json`` (the typed record).

The record's target is the config schema's own type (:class:`ttcbench._record.TargetSpec`),
and the document is plain data before any work (:mod:`ttcbench._run.canonical`), so nothing
the schema accepts can fail once the cells have run.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ttcbench._files import write_json
from ttcbench._record import read_record
from ttcbench._run.provenance import provenance
from ttcbench._run.resolve import parse_config
from ttcbench.errors import ConfigError

from .conftest import run_cli, short_scene, write_config

#: the custom-colour form of docs/method.md (a run of it ended in an internal error once)
CUSTOM = {"ranges": [[[0, 80, 40], [10, 255, 255]], [[170, 80, 40], [179, 255, 255]]]}

_text = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)
_number = st.one_of(st.integers(-10**30, 10**30), st.floats(allow_nan=True, allow_infinity=True))
_leaf = st.one_of(st.none(), st.booleans(), _number, _text)
_value = st.recursive(_leaf, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(_text, inner, max_size=3)), max_leaves=8)
_hsv = st.tuples(st.integers(0, 179), st.integers(0, 255), st.integers(0, 255)).map(list)
_color = st.one_of(st.none(), st.sampled_from(["red", "green", "blue", "yellow"]),
                   st.lists(st.tuples(_hsv, _hsv).map(list), min_size=1, max_size=3)
                   .map(lambda r: {"ranges": r}))
_roi = st.one_of(st.none(), st.tuples(st.integers(-50, 500), st.integers(-50, 500),
                                      st.integers(1, 400), st.integers(1, 400)).map(list))
_name = st.from_regex(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,12}", fullmatch=True)


@st.composite
def documents(draw: st.DrawFn) -> dict:
    """A config the schema accepts: targets, nested parameters, unicode, odd numbers."""
    names = draw(st.lists(_name, min_size=1, max_size=2, unique=True))
    sequences = []
    for name in names:
        seq: dict = {"name": name, "synthetic": short_scene(frames=4)}
        target = {k: v for k, v in (("color", draw(_color)), ("roi", draw(_roi)))
                  if v is not None}
        if target:
            seq["target"] = target
        sequences.append(seq)
    notes = draw(st.lists(st.dictionaries(_text, _value, max_size=3), min_size=1, max_size=2,
                          unique_by=lambda d: json.dumps(d, sort_keys=True, default=str)))
    return {"name": draw(_name), "description": draw(st.one_of(st.none(), _text)),
            "sequences": sequences,
            "segmenters": [{"saturated": {"notes": n}} for n in notes],
            "models": [{"inverse-line": {"window": draw(st.integers(2, 1000))}}]}


def _json(value: object) -> str:
    return json.dumps(value, sort_keys=True)  # NaN and Infinity as the record writes them


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=documents())
def test_every_accepted_config_round_trips_through_run_json(doc: dict, host, tmp_path_factory):
    doc = yaml.safe_load(yaml.safe_dump(doc, allow_unicode=True))  # as a config file gives it
    config = parse_config(doc, host)
    record = provenance(config, {"total": 1.0}, {}, 1, ranked_by="rte_median", notes=[],
                        failed={})
    path = tmp_path_factory.mktemp("rec") / "run.json"
    write_json(path, record.to_json())
    back = read_record(path)
    assert _json(back.to_json()) == _json(record.to_json())
    assert _json(back.config) == _json(config.raw)
    for seq, entry in zip(config.sequences, back.sequences, strict=True):
        assert entry.target.color == seq.target.color
        assert (list(entry.target.roi) if entry.target.roi else None) == \
            (list(seq.target.roi) if seq.target.roi else None)
    for spec, entry, given_ in zip(config.segmenters, back.segmenters, doc["segmenters"],
                                   strict=True):
        assert _json(entry.params) == _json(spec.params) and entry.label == spec.label
        assert _json(entry.params["notes"]) == _json(given_["saturated"]["notes"])


def test_a_non_finite_parameter_stays_a_number_in_the_record(host, tmp_path: Path):
    doc = {"sequences": [{"name": "a", "synthetic": short_scene(frames=4)}],
           "segmenters": [{"saturated": {"notes": {"gain": math.inf, "bias": math.nan}}}],
           "models": ["inverse-line"]}
    config = parse_config(doc, host)
    record = provenance(config, {}, {}, 1, ranked_by="rte_median", notes=[], failed={})
    write_json(tmp_path / "run.json", record.to_json())
    notes = read_record(tmp_path / "run.json").segmenters[0].params["notes"]
    assert notes["gain"] == math.inf and math.isnan(notes["bias"])  # was null, then "twice"


@pytest.mark.parametrize(("text", "line"), [
    ("description: &a [*a]", "description[0]: a recursive YAML alias"),
    ("description: !!set {a, b}", "description: a set (!!set) has no order"),
    ('description: "\\ud800"', "description: '\\ud800' is not Unicode text"),
    ("description: !!binary gIGC", "description: binary data (!!binary)"),
    ("x-anchor: !!set {a}\nname: ok", None),  # x- keys hold anchors and are dropped
])
def test_what_json_cannot_hold_is_refused_before_any_work(text: str, line: str | None, host):
    doc = yaml.safe_load(text + "\nsequences: [{name: a, synthetic: {frames: 4}}]\n"
                         "segmenters: [saturated]\nmodels: [inverse-line]\n")
    if line is None:
        parse_config(doc, host)
        return
    with pytest.raises(ConfigError, match="^" + re.escape(line)):
        parse_config(doc, host)


@pytest.mark.parametrize("how", ["config", "--set"])
def test_a_run_with_a_custom_colour_writes_its_record_and_report(how: str, tmp_path: Path):
    seq = {"name": "s1", "synthetic": short_scene(frames=30)}
    if how == "config":
        seq["target"] = {"color": CUSTOM}
    cfg = write_config(tmp_path / "c.yaml", {"name": "custom", "sequences": [seq],
                                             "segmenters": ["saturated"],
                                             "models": ["inverse-line"]})
    extra = ["--set", f"sequences.s1.target={json.dumps({'color': CUSTOM})}"] \
        if how == "--set" else []
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--no-plots", *extra)
    assert res.returncode == 0, res.stderr
    assert "internal error" not in res.stderr
    assert read_record(out / "run.json").sequences[0].target.color == CUSTOM
    assert (out / "report.html").is_file()
    assert run_cli("report", str(out)).returncode == 0


def test_an_output_that_fails_after_the_cells_keeps_them_and_resume_finishes(
        host, tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    from ttcbench._run import runner
    from ttcbench._run.options import ExecOptions
    from ttcbench.errors import OutputError

    doc = {"name": "kept", "sequences": [{"name": "a", "synthetic": short_scene(frames=12)}],
           "segmenters": ["saturated"], "models": ["inverse-line"]}
    out = tmp_path / "out"

    def broken(*_args: object, **_kw: object) -> None:
        raise ValueError("a value the report cannot hold")

    monkeypatch.setattr(runner, "provenance", broken)
    with pytest.raises(OutputError) as err:
        runner.run(parse_config(doc, host), out, ExecOptions(plots=False))
    assert err.value.exit_code == 1
    assert str(err.value).startswith("writing run.json failed (ValueError: a value the report")
    assert "1 finished cell(s) are kept" in str(err.value) and "--resume" in str(err.value)
    assert list((out / "cells").iterdir()) and (out / "predictions.csv").is_file()
    monkeypatch.undo()
    res = runner.run(parse_config(doc, host), out, ExecOptions(plots=False, resume=True))
    assert (out / "run.json").is_file() and len(res.cells) == 1
