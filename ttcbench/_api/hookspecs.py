"""pluggy hook specifications of the ``ttcbench`` entry-point group.

A plugin distribution declares, in its ``pyproject.toml``::

    [project.entry-points.ttcbench]
    my-plugin = "my_package._plugin"

and that module implements any of these hooks with :data:`hookimpl`, each returning a list of
plugin classes.
"""

from __future__ import annotations

import pluggy

from ttcbench._api.interfaces import Segmenter, SizeModel, Source

__all__ = ["PROJECT", "hookimpl", "hookspec"]

PROJECT = "ttcbench"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def ttcbench_segmenters() -> list[type[Segmenter]]:  # type: ignore[empty-body]
    """Return the segmenter classes this plugin provides."""


@hookspec
def ttcbench_size_models() -> list[type[SizeModel]]:  # type: ignore[empty-body]
    """Return the size model classes this plugin provides."""


@hookspec
def ttcbench_sources() -> list[type[Source]]:  # type: ignore[empty-body]
    """Return the sequence source classes this plugin provides."""
