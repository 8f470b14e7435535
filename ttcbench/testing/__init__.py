"""Conformance kit for plugins: checks that a plugin honours its contract.

Segmenters, size models, sources and warning policies each have their checks.
In a plugin distribution's tests, one line per class runs every check as its own test::

    from ttcbench.testing import model_conformance, segmenter_conformance

    test_my_model = model_conformance(MyModel)
    test_my_segmenter = segmenter_conformance(
        MySegmenter, expected_failures={"size_on_rendered_frame": "measures the width"})

Each check is also a function of its own (``check_model_deterministic(cls, params=...,
noiseless_params=...)`` and so on), and :func:`check_size_model`, :func:`check_segmenter`,
:func:`check_source` and :func:`check_policy` run them all outside pytest (raising
``AssertionError`` naming the check and the plugin). The checks use the same contract
functions as the runner. Needs ``pytest`` and ``hypothesis``
(``pip install robot-ttcbench[testing]``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ttcbench._api.interfaces import Policy, Segmenter, SizeModel, Source
from ttcbench._paths import data_dir
from ttcbench.testing._common import Check, KitDependencyError, as_test
from ttcbench.testing._models import (
    check_model_builds_from_params,
    check_model_deterministic,
    check_model_forecast_approaching,
    check_model_interface_types,
    check_model_intervals,
    check_model_missing_and_non_finite,
    check_model_noiseless_accuracy,
    check_model_not_approaching,
    check_model_pickles,
    check_model_random_streams,
    size_model_checks,
)
from ttcbench.testing._policies import (
    check_policy_builds_from_params,
    check_policy_decides_bools,
    check_policy_deterministic,
    check_policy_pickles,
    check_policy_quiet_when_not_approaching,
    check_policy_random_estimates,
    check_policy_warns_before_contact,
    policy_checks,
)
from ttcbench.testing._segmenters import (
    check_segmenter_builds_from_params,
    check_segmenter_deterministic,
    check_segmenter_odd_images,
    check_segmenter_pickles,
    check_segmenter_size_on_rendered_frame,
    odd_images,
    rendered_frame,
    segmenter_checks,
)
from ttcbench.testing._sources import (
    check_source_fingerprint_is_stable,
    check_source_frames,
    check_source_ground_truth,
    check_source_interface,
    check_source_pickles,
    source_checks,
)

__all__ = [
    "Check",
    "KitDependencyError",
    "check_model_builds_from_params",
    "check_model_deterministic",
    "check_model_forecast_approaching",
    "check_model_interface_types",
    "check_model_intervals",
    "check_model_missing_and_non_finite",
    "check_model_noiseless_accuracy",
    "check_model_not_approaching",
    "check_model_pickles",
    "check_model_random_streams",
    "check_policy",
    "check_policy_builds_from_params",
    "check_policy_decides_bools",
    "check_policy_deterministic",
    "check_policy_pickles",
    "check_policy_quiet_when_not_approaching",
    "check_policy_random_estimates",
    "check_policy_warns_before_contact",
    "check_segmenter",
    "check_segmenter_builds_from_params",
    "check_segmenter_deterministic",
    "check_segmenter_odd_images",
    "check_segmenter_pickles",
    "check_segmenter_size_on_rendered_frame",
    "check_size_model",
    "check_source",
    "check_source_fingerprint_is_stable",
    "check_source_frames",
    "check_source_ground_truth",
    "check_source_interface",
    "check_source_pickles",
    "data_dir",
    "model_conformance",
    "odd_images",
    "policy_checks",
    "policy_conformance",
    "rendered_frame",
    "segmenter_checks",
    "segmenter_conformance",
    "size_model_checks",
    "source_checks",
    "source_conformance",
]


def _run_all(checks: list[Check]) -> None:
    for check in checks:
        check()


def check_size_model(cls: type[SizeModel], **kwargs: Any) -> None:
    """Run every size-model check (keywords as in :func:`size_model_checks`)."""
    _run_all(size_model_checks(cls, **kwargs))


def check_segmenter(cls: type[Segmenter], **kwargs: Any) -> None:
    """Run every segmenter check (keywords as in :func:`segmenter_checks`)."""
    _run_all(segmenter_checks(cls, **kwargs))


def check_source(cls: type[Source], **kwargs: Any) -> None:
    """Run every source check (keywords as in :func:`source_checks`)."""
    _run_all(source_checks(cls, **kwargs))


def check_policy(cls: type[Policy], **kwargs: Any) -> None:
    """Run every policy check (keywords as in :func:`policy_checks`)."""
    _run_all(policy_checks(cls, **kwargs))


def policy_conformance(cls: type[Policy], *, expected_failures: Mapping[str, str] | None = None,
                       **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each policy check as its own case."""
    return as_test(policy_checks(cls, **kwargs), expected_failures)


def model_conformance(cls: type[SizeModel], *, expected_failures: Mapping[str, str] | None = None,
                      **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each size-model check as its own case."""
    return as_test(size_model_checks(cls, **kwargs), expected_failures)


def segmenter_conformance(cls: type[Segmenter], *,
                          expected_failures: Mapping[str, str] | None = None,
                          **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each segmenter check as its own case."""
    return as_test(segmenter_checks(cls, **kwargs), expected_failures)


def source_conformance(cls: type[Source], *, expected_failures: Mapping[str, str] | None = None,
                       **kwargs: Any) -> Callable[[Check], None]:
    """A parametrized pytest test running each source check as its own case."""
    return as_test(source_checks(cls, **kwargs), expected_failures)
