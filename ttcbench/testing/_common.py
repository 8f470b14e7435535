"""What the checks share: failure messages, registration, pytest parametrisation."""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["Check", "KitDependencyError", "as_test", "bind", "fail", "guarded",
           "registered_check", "require"]


class KitDependencyError(ImportError):
    """The kit itself lacks a tool (``pytest``, ``hypothesis``): no fault of the plugin."""


def require(module: str) -> Any:
    """Import ``module`` for the kit, or say which extra installs it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise KitDependencyError(
            f"the ttcbench conformance kit needs '{module}', which is not installed (no fault "
            "of the plugin): pip install 'robot-ttcbench[testing]'") from None

#: a bound check: call it to run it; it raises AssertionError naming itself on failure
Check = Callable[[], None]


def fail(cls: type, check: str, why: str) -> AssertionError:
    """An AssertionError naming the class, its plugin name and the check."""
    name = getattr(cls, "name", "?")
    return AssertionError(f"{cls.__module__}.{cls.__qualname__} ('{name}'), check "
                          f"'{check}': {why}")


def guarded(cls: type, name: str, check: Check) -> Check:
    """Turn any exception a check provokes into an AssertionError naming the check."""
    def run() -> None:
        try:
            check()
        except (AssertionError, KitDependencyError):
            raise
        except Exception as exc:
            raise fail(cls, name, f"raised {type(exc).__name__}: {exc}") from exc

    run.__name__ = name
    return run


def bind(cls: type, funcs: Sequence[Callable[..., None]], **kwargs: Any) -> list[Check]:
    """Bind module-level ``check_*`` functions to a class and options, as named checks."""
    checks = []
    for func in funcs:
        name = re.sub(r"^check_((model|segmenter|source|policy)_)?", "", func.__name__)
        checks.append(guarded(cls, name, functools.partial(func, cls, **kwargs)))
    return checks


def registered_check(kind: str) -> Callable[..., None]:
    """A check that an installed entry point registers the class under its name."""
    def check_registered(cls: type, **_: Any) -> None:
        from ttcbench._api.host import load_plugins

        info = load_plugins(strict=False).get(kind, getattr(cls, "name", ""))
        if info.cls is not cls:
            raise fail(cls, "registered", f"the entry point registers {info.cls!r} instead")

    return check_registered


def as_test(checks: list[Check],
            expected_failures: Mapping[str, str] | None = None) -> Callable[[Check], None]:
    """A parametrized pytest test running each check as its own case.

    ``expected_failures`` maps check names to the reason they are known to fail; those cases
    are marked ``xfail(strict=True)``, so a fix is noticed.
    """
    require("pytest")  # a clear line naming the extra when it is missing
    import pytest

    expected = dict(expected_failures or {})
    unknown = sorted(set(expected) - {c.__name__ for c in checks})
    if unknown:
        raise ValueError(f"expected_failures names unknown checks: {', '.join(unknown)}")
    params = [pytest.param(c, id=c.__name__, marks=[pytest.mark.xfail(
        reason=expected[c.__name__], strict=True)] if c.__name__ in expected else [])
        for c in checks]

    @pytest.mark.parametrize("check", params)
    def test_conformance(check: Check) -> None:
        check()

    return test_conformance
