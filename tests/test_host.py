from importlib import metadata

import pytest

from ttcbench._api.host import load_plugins
from ttcbench.errors import PluginError


def _ep(name, module):
    return metadata.EntryPoint(name=name, value=f"tests.plugins.inprocess.{module}",
                               group="ttcbench")


def test_plugins_come_from_their_distributions(host):
    got = {(kind, name): info.distribution
           for kind, reg in host.plugins.items() for name, info in reg.items()}
    assert got[("segmenter", "saturated")] == "ttcbench-reference"
    assert got[("model", "inverse-line")] == "ttcbench-reference"
    for src in ("synthetic", "folder", "video"):
        assert got[("source", src)] == "robot-ttcbench"
    assert not host.failures


def test_broken_plugins_are_isolated():
    eps = [*metadata.entry_points(group="ttcbench"), _ep("broken", "broken_import"),
           _ep("bad", "bad_hooks"), _ep("good", "good")]
    host = load_plugins(strict=False, entry_points=eps)
    assert "constant" in host.names("model")
    assert "inverse-line" in host.names("model")
    causes = " | ".join(str(f) for f in host.failures)
    assert "entry point 'broken'" in causes and "dependency is missing" in causes
    assert "hook ttcbench_size_models" in causes and "registration exploded" in causes
    assert "expected a subclass of ttcbench.Segmenter" in causes
    assert len(host.failures) == 3


def test_strict_mode_makes_failures_fatal(monkeypatch):
    eps = [_ep("broken", "broken_import")]
    with pytest.raises(PluginError, match="dependency is missing"):
        load_plugins(strict=True, entry_points=eps)
    monkeypatch.setenv("TTCBENCH_STRICT_PLUGINS", "1")
    with pytest.raises(PluginError):
        load_plugins(entry_points=eps)


def test_duplicate_names_are_an_error_naming_both():
    eps = [*metadata.entry_points(group="ttcbench"), _ep("clash", "clash")]
    host = load_plugins(strict=False, entry_points=eps)
    clash = [str(f) for f in host.failures if "'inverse-line'" in str(f)]
    assert len(clash) == 1 and "ttcbench-reference" in clash[0] and "<unknown>" in clash[0]
    with pytest.raises(PluginError, match=r"registered by both .* and .*; uninstall one") as err:
        host.get("model", "inverse-line")
    assert f"ttcbench-reference {metadata.version('ttcbench-reference')}" in str(err.value)


def test_unknown_name_lists_available_closest_first(host):
    with pytest.raises(PluginError, match="available: inverse-line"):
        host.get("model", "inverse-lin")


def test_sys_exit_at_import_is_reported_and_skipped():
    eps = [*metadata.entry_points(group="ttcbench"), _ep("refuses", "exits_at_import")]
    host = load_plugins(strict=False, entry_points=eps)
    assert "inverse-line" in host.names("model")
    (failure,) = [f for f in host.failures if f.entry_point == "refuses"]
    assert "SystemExit: this plugin refuses to load" in str(failure)


def test_what_a_plugin_prints_while_loading_goes_to_stderr(capfd):
    """stdout holds the tables (``ttcbench leaderboard > board.txt``): a plugin's print at
    import or in its hook is not part of them."""
    host = load_plugins(strict=False, entry_points=[_ep("chatty", "prints_at_import")])
    assert not host.failures
    out, err = capfd.readouterr()
    assert out == ""
    assert "hello from a plugin's import" in err and "hello from a plugin's hook" in err


def test_plugins_name_prints_the_parameters_from_the_model(host):
    """`ttcbench plugins` showed no parameters; a source's (focal_px) appeared only in errors."""
    from ttcbench._api.describe import parameters, parameters_markdown

    from .conftest import run_cli

    rows = {p.name: p for p in parameters(host.get("source", "video").cls.Params)}
    assert rows["focal_px"].type == "float | None" and rows["focal_px"].bounds == "> 0"
    assert rows["path"].default == "(required)" and "focal length" in rows["focal_px"].description
    assert parameters_markdown(host.get("source", "video").cls.Params).count("\n") == \
        2 + len(rows)
    res = run_cli("plugins", "video")
    assert res.returncode == 0 and "focal_px" in res.stdout and "a source from" in res.stdout
    bad = run_cli("plugins", "vidoe")
    assert bad.returncode == 2 and "did you mean 'video'" in bad.stderr
