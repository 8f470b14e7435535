"""pluggy hook specifications of the ``ttcbench`` entry-point group.

A plugin distribution declares, in its ``pyproject.toml``::

    [project.entry-points.ttcbench]
    my-plugin = "my_package._plugin"

and that module implements any of the hooks with :data:`hookimpl`, each returning a list of
plugin classes. There is one hook per plugin kind (:data:`~ttcbench._api.interfaces.PLUGIN_KINDS`),
named after it: ``ttcbench_segmenters``, ``ttcbench_size_models``, ``ttcbench_sources``,
``ttcbench_policies``;
``ttcbench_bench_items`` adds figures to ``ttcbench bench`` (see :mod:`ttcbench.bench`).
"""

from __future__ import annotations

from typing import Any

import pluggy

from ttcbench._api.interfaces import PLUGIN_KINDS, Plugin

__all__ = ["PROJECT", "HookSpecs", "hookimpl", "hookspec"]

PROJECT = "ttcbench"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


def _spec(base: type[Plugin]) -> Any:
    def spec() -> list[type[Plugin]]:  # type: ignore[empty-body]  # a specification
        """Return the plugin classes of this kind."""

    spec.__name__ = spec.__qualname__ = base.hook_name()
    spec.__doc__ = f"Return the {base.kind_title.lower()} (subclasses of {base.__name__}) " \
                   "this plugin provides."
    return hookspec(spec)


@hookspec
def ttcbench_bench_items() -> list[Any]:  # type: ignore[empty-body]  # a specification
    """Return callables ``(BenchContext) -> list[BenchRow]`` for ``ttcbench bench``."""


#: the hook specifications: one per plugin kind, and the bench items
HookSpecs = type("HookSpecs", (), {
    **{base.hook_name(): staticmethod(_spec(base)) for base in PLUGIN_KINDS},
    "ttcbench_bench_items": staticmethod(ttcbench_bench_items)})
