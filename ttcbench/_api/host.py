"""Plugin discovery through the ``ttcbench`` entry-point group.

Discovery isolates failures: a plugin whose import or registration fails, or that registers a
name another distribution already holds, is recorded as a :class:`LoadFailure` and skipped while
the others load; ``strict=True`` (``--strict-plugins``, ``TTCBENCH_STRICT_PLUGINS=1``) makes any
failure fatal.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib import metadata
from types import ModuleType
from typing import Any

import pluggy

from ttcbench._api import hookspecs
from ttcbench._api.interfaces import NAME_PATTERN, PLUGIN_KINDS, Plugin
from ttcbench._api.suggest import closest_first
from ttcbench.errors import PluginError

__all__ = ["KINDS", "LoadFailure", "PluginHost", "PluginInfo", "load_plugins"]

#: base class of each plugin kind, by kind name (derived from the interfaces)
KINDS: dict[str, type[Plugin]] = {base.kind: base for base in PLUGIN_KINDS}


@dataclass(frozen=True)
class PluginInfo:
    """A registered plugin class and where it came from."""

    kind: str
    name: str
    cls: type[Plugin]
    distribution: str
    version: str
    entry_point: str

    @property
    def description(self) -> str:
        """One-line description (the class docstring's first line)."""
        return self.cls.description()


@dataclass(frozen=True)
class LoadFailure:
    """A plugin entry point that could not be loaded or registered."""

    distribution: str
    entry_point: str
    cause: str
    hook: str = ""

    def __str__(self) -> str:
        hook = f", hook {self.hook}" if self.hook else ""
        return f"{self.distribution} (entry point '{self.entry_point}'{hook}): {self.cause}"


@dataclass
class PluginHost:
    """The registry of every discovered segmenter, size model and source."""

    plugins: dict[str, dict[str, PluginInfo]] = field(
        default_factory=lambda: {kind: {} for kind in KINDS})
    failures: list[LoadFailure] = field(default_factory=list)
    #: ``ttcbench bench`` items contributed by plugins: (distribution, callable)
    bench_items: list[tuple[str, Callable[..., Any]]] = field(default_factory=list)
    _conflicts: dict[tuple[str, str], list[str]] = field(default_factory=dict)

    def names(self, kind: str) -> list[str]:
        """Sorted names of the registered plugins of ``kind``."""
        return sorted(self.plugins[kind])

    def get(self, kind: str, name: str) -> PluginInfo:
        """Look up a plugin; the error lists the available names, the closest first."""
        if (kind, name) in self._conflicts:
            dists = " and ".join(self._conflicts[(kind, name)])
            raise PluginError(f"{kind} '{name}' is registered by both {dists}; "
                              "uninstall one of them")
        try:
            return self.plugins[kind][name]
        except KeyError:
            avail = ", ".join(closest_first(name, self.plugins[kind])) or "(none installed)"
            raise PluginError(f"unknown {kind} '{name}'; available: {avail}") from None

    def add(self, info: PluginInfo) -> None:
        """Register ``info``; a name held by another distribution becomes a conflict."""
        registry = self.plugins[info.kind]
        key = (info.kind, info.name)
        if key in self._conflicts:
            self._conflicts[key].append(_dist_label(info))
            return
        other = registry.get(info.name)
        if other is None:
            registry[info.name] = info
            return
        del registry[info.name]
        self._conflicts[key] = [_dist_label(other), _dist_label(info)]
        self.failures.append(LoadFailure(
            info.distribution, info.entry_point,
            f"{info.kind} name '{info.name}' is also registered by {_dist_label(other)}"))

    def versions(self) -> dict[str, str]:
        """Distribution name to version, for provenance."""
        return {i.distribution: i.version for kind in self.plugins.values() for i in kind.values()}


def _dist_label(info: PluginInfo) -> str:
    return f"{info.distribution} {info.version}"


def _entry_points() -> Iterable[metadata.EntryPoint]:
    return metadata.entry_points(group=hookspecs.PROJECT)


def _dist_of(ep: metadata.EntryPoint) -> tuple[str, str]:
    dist = getattr(ep, "dist", None)
    if dist is None:
        return ("<unknown>", "")
    return (dist.metadata["Name"] or "<unknown>", dist.version or "")


def _check_class(kind: str, cls: Any) -> str | None:
    base = KINDS[kind]
    if not (isinstance(cls, type) and issubclass(cls, base)):
        return f"returned {cls!r}, expected a subclass of ttcbench.{base.__name__}"
    if not NAME_PATTERN.match(cls.name or ""):
        return (f"{cls.__name__}.name must be short, lower-case and hyphenated "
                f"(got {cls.name!r})")
    return None


def _register_module(host: PluginHost, manager: pluggy.PluginManager, module: ModuleType,
                     ep: metadata.EntryPoint) -> None:
    dist, version = _dist_of(ep)
    manager.register(module, name=f"{dist}:{ep.name}")
    for kind, base in KINDS.items():
        hook_name = base.hook_name()
        impls = [i for i in getattr(manager.hook, hook_name).get_hookimpls() if i.plugin is module]
        for impl in impls:
            func: Callable[[], Any] = impl.function
            try:
                classes = list(func())
            except BaseException as exc:  # a third-party hook may raise anything
                if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                    raise
                host.failures.append(LoadFailure(dist, ep.name, _cause(exc), hook_name))
                continue
            for cls in classes:
                problem = _check_class(kind, cls)
                if problem:
                    host.failures.append(LoadFailure(dist, ep.name, problem, hook_name))
                    continue
                host.add(PluginInfo(kind, cls.name, cls, dist, version, ep.name))
    _register_bench_items(host, manager, module, dist, ep)


def _register_bench_items(host: PluginHost, manager: pluggy.PluginManager, module: ModuleType,
                          dist: str, ep: metadata.EntryPoint) -> None:
    impls = [i for i in manager.hook.ttcbench_bench_items.get_hookimpls() if i.plugin is module]
    for impl in impls:
        try:
            func: Callable[[], Any] = impl.function
            items = list(func())
        except BaseException as exc:  # a third-party hook may raise anything
            if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                raise
            host.failures.append(LoadFailure(dist, ep.name, _cause(exc), "ttcbench_bench_items"))
            continue
        host.bench_items += [(dist, item) for item in items if callable(item)]


def _cause(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def load_plugins(strict: bool | None = None,
                 entry_points: Iterable[metadata.EntryPoint] | None = None) -> PluginHost:
    """Discover and register every installed ttcbench plugin.

    Parameters
    ----------
    strict : bool, optional
        Raise :class:`~ttcbench.errors.PluginError` on the first failure; defaults to the
        environment variable ``TTCBENCH_STRICT_PLUGINS`` (``1`` = strict).
    entry_points : iterable of EntryPoint, optional
        Entry points to load instead of the installed ones (for tests).
    """
    if strict is None:
        strict = os.environ.get("TTCBENCH_STRICT_PLUGINS", "") not in ("", "0")
    host = PluginHost()
    manager = pluggy.PluginManager(hookspecs.PROJECT)
    manager.add_hookspecs(hookspecs.HookSpecs)
    eps = sorted(_entry_points() if entry_points is None else entry_points,
                 key=lambda e: (_dist_of(e)[0], e.name))
    for ep in eps:
        try:
            # stdout is the tables' (``ttcbench leaderboard ... > board.txt``): a plugin's
            # prints while it loads go to stderr
            with contextlib.redirect_stdout(sys.stderr):
                module = ep.load()
                _register_module(host, manager, module, ep)
        except BaseException as exc:  # import errors of third-party code are isolated
            if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                raise
            host.failures.append(LoadFailure(_dist_of(ep)[0], ep.name, _cause(exc)))
    if strict and host.failures:
        raise PluginError("plugin loading failed (strict mode): "
                          + "; ".join(str(f) for f in host.failures))
    return host
