"""``--set`` overrides and ``--sequences/--segmenters/--models`` selection of a run config."""

import json
from pathlib import Path

import pytest

from ttcbench._run.resolve import parse_config
from ttcbench._run.select import Selection, add_plugins, apply_overrides, parse_addition, select
from ttcbench.errors import ConfigError

from .conftest import run_cli, short_scene, write_config

DOC = {"name": "sel",
       "sequences": [{"name": "cyl", "synthetic": short_scene()},
                     {"name": "many", "seeds": [1, 2, 3], "synthetic": short_scene()}],
       "segmenters": ["saturated", {"saturated": {"s_min": 60}}],
       "models": ["inverse-line", {"twopoint": {}}, {"twopoint": {"gap": 3}}]}


def test_a_set_walks_keys_indices_sequence_names_and_plugin_names():
    out = apply_overrides(DOC, ["metrics.rank_by=rte_median", "sequences.cyl.synthetic.frames=30",
                                "sequences.1.seeds=[7]", "models.inverse-line.window=5",
                                "models.2.twopoint.gap=4"])
    assert out["metrics"] == {"rank_by": "rte_median"}
    assert out["sequences"][0]["synthetic"]["frames"] == 30
    assert out["sequences"][1]["seeds"] == [7]
    assert out["models"][0] == {"inverse-line": {"window": 5}}
    assert out["models"][2] == {"twopoint": {"gap": 4}}
    assert DOC["sequences"][0]["synthetic"]["frames"] == 40  # the document is not changed


@pytest.mark.parametrize(("item", "says"), [
    ("metrics", "expected KEY.PATH=VALUE"),
    ("sequences.cyll.synthetic.frames=3", "no item 'cyll' in sequences (items: cyl, many) "
                                          "(did you mean 'cyl'?)"),
    ("models.twopoint.gap=2", "listed 2 times in models; use its index"),
    ("sequences.5.name=x", "sequences has 2 items (got index 5)"),
    ("name.x=1", "name is a value, not a section"),
    ("metrics.rank_by=[1", "--set 'metrics.rank_by=[1'"),
    # an entry of a plugin list is never replaced silently (models.-1=NAME replaced the last)
    ("models.-1=imm", "would replace models[-1] ('twopoint') with 'imm'"),
    ("models.inverse-line=imm", "add a plugin with --add-models NAME"),
])
def test_a_bad_set_is_one_line_naming_it(item: str, says: str):
    with pytest.raises(ConfigError, match=None) as err:
        apply_overrides(DOC, [item])
    assert says in str(err.value)


def test_a_mapping_set_on_a_plugin_entry_is_its_parameters():
    """``models.NAME={...}`` made a plugin named after the first parameter."""
    out = apply_overrides(DOC, ["models.inverse-line={window: 5}", "models.2={gap: 5, x: 1}"])
    assert out["models"][0] == {"inverse-line": {"window": 5}}
    assert out["models"][2] == {"twopoint": {"gap": 5, "x": 1}}  # merged into its own


def test_an_addition_is_a_plugin_entry_with_yaml_values():
    assert parse_addition("imm", "--add-models") == {"imm": {}}
    assert parse_addition("my:a=[1, 2],b={c: 3},s='x,y',f=0.5", "--add-models") == {
        "my": {"a": [1, 2], "b": {"c": 3}, "s": "x,y", "f": 0.5}}
    for bad in (":a=1", "m:a", "m:a=[1"):
        with pytest.raises(ConfigError, match="--add-models"):
            parse_addition(bad, "--add-models")


def test_added_plugins_join_the_suite_and_survive_a_selection(host):
    data = add_plugins(DOC, "models", [{"twopoint": {"gap": 7}}])
    config = parse_config(data, host, selection=Selection(models=("inverse-line",),
                                                          added_models=1))
    assert [m.label for m in config.models] == ["inverse-line", "twopoint(gap=7)"]
    assert len(DOC["models"]) == 3  # the document is not changed


def test_an_override_meets_the_configs_own_checks(host):
    data = apply_overrides(DOC, ["metrics.rank_by=rte_mediam"])
    with pytest.raises(ConfigError, match="did you mean 'rte_median'"):
        parse_config(data, host)


def test_selection_keeps_matching_items_and_records_the_subset(host):
    config = parse_config(DOC, host)
    sub = select(config, Selection(sequences=("cyl", "many-s2"), segmenters=("*s_min*",),
                                   models=("twopoint*",)))
    assert [s.name for s in sub.sequences] == ["cyl", "many-s2"]
    assert [s.label for s in sub.segmenters] == ["saturated(s_min=60)"]
    assert [m.label for m in sub.models] == ["twopoint", "twopoint(gap=3)"]
    # the recorded config is the one that runs: resume and compare see the subset
    assert sub.raw["sequences"][1]["seeds"] == [2]
    assert sub.raw["segmenters"] == [{"saturated": {"s_min": 60}}]
    assert len(sub.raw["models"]) == 2 and len(config.raw["models"]) == 3


def test_a_pattern_that_matches_nothing_is_refused_with_the_names(host):
    config = parse_config(DOC, host)
    with pytest.raises(ConfigError, match=r"--models 'imm' matches none of: inverse-line, "):
        select(config, Selection(models=("imm",)))  # not configured here


def test_run_selects_overrides_and_writes_under_runs_by_default(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", DOC)
    res = run_cli("run", str(cfg), "--sequences", "cyl", "--segmenters", "saturated",
                  "--models", "inverse-line,twopoint", "--set",
                  "sequences.cyl.synthetic.frames=30", "--no-plots", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    (out,) = (tmp_path / "runs").glob("sel-*")
    record = json.loads((out / "run.json").read_text())
    assert [s["name"] for s in record["sequences"]] == ["cyl"]
    assert record["config"]["sequences"][0]["synthetic"]["frames"] == 30
    assert f"open {out.relative_to(tmp_path)}/report.html" in res.stdout
    # without --out, nothing is written beside the config
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml", "runs"]


def test_shipped_suites_run_by_name_and_are_listed():
    res = run_cli("suites")
    assert res.returncode == 0, res.stderr
    names = [line.split()[0] for line in res.stdout.splitlines()]
    assert {"quick", "paper", "hard", "real", "kitti-sample"} <= set(names)
    bad = run_cli("run", "quik")
    assert bad.returncode == 2
    assert "no shipped suite of that name" in bad.stderr and "did you mean 'quick'" in bad.stderr


def test_a_segmenter_left_out_is_not_asked_about_the_sequences(tmp_path: Path):
    """``--segmenters direct`` on a config whose ``color`` cannot measure one sequence (no
    colour given): the run goes on with the segmenter chosen; without the choice, one line."""
    pytest.importorskip("ttcbench_segmenters")
    wall = short_scene(obstacle={"shape": "wall", "texture": "print", "distance_m": 1.2})
    doc = {"name": "sel", "sequences": [{"name": "wall", "synthetic": wall,
                                         "target": {"roi": [20, 20, 40, 40]}}],
           "segmenters": ["color", "saturated"], "models": ["inverse-line"]}
    path = write_config(tmp_path / "c.yaml", doc)
    res = run_cli("run", str(path), "--out", str(tmp_path / "all"), "--no-plots", "--quiet")
    assert res.returncode == 2 and "segmenters[0] on sequence 'wall'" in res.stderr
    res = run_cli("run", str(path), "--out", str(tmp_path / "one"), "--no-plots", "--quiet",
                  "--segmenters", "saturated")
    assert res.returncode == 0, res.stderr
