"""Conformance checks of a warning policy class (``check_policy_*``)."""

from __future__ import annotations

import math
import pickle
from typing import Any

import numpy as np

from ttcbench._api.contract import check_decision
from ttcbench._api.interfaces import Policy
from ttcbench._api.values import Estimate
from ttcbench.errors import PluginContractError
from ttcbench.intervals import rate_interval
from ttcbench.testing._common import Check, bind, fail, registered_check, require

__all__ = ["check_policy_builds_from_params", "check_policy_decides_bools",
           "check_policy_deterministic", "check_policy_pickles",
           "check_policy_quiet_when_not_approaching", "check_policy_random_estimates",
           "check_policy_warns_before_contact", "policy_checks"]

FPS = 30.0
Params = dict[str, Any]


def approach(frames: int = 150, noise: float = 0.02, seed: int = 0) -> list[Estimate]:
    """Estimates of a constant-speed approach reaching contact at frame ``frames``.

    The TTC is the truth times a relative error of std ``noise``, the intervals those of a
    calibrated belief on the rate (90 %), sizes those of a 0.3 m obstacle at f = 500 px.
    """
    rng = np.random.default_rng(seed)
    out = []
    for k in range(frames):
        true = float(frames - k)
        rate = (1.0 / true) * (1.0 + noise * float(rng.normal()))
        ttc = 1.0 / rate if rate > 0 else math.inf
        size = 150.0 / (0.01 * true)
        out.append(Estimate(size=size, size_rate=size / true, ttc_frames=ttc, contact_in=ttc,
                            ttc_interval=rate_interval(rate, noise / true, 0.9),
                            contact_interval=rate_interval(rate, noise / true, 0.9),
                            size_accel=2.0 * size / true ** 2))
    return out


def standstill(frames: int = 150) -> list[Estimate]:
    """Estimates of a robot standing still: TTC inf, 'never' within every interval."""
    return [Estimate(size=80.0, size_rate=0.0, ttc_frames=math.inf, contact_in=math.inf,
                     ttc_interval=(400.0, math.inf), contact_interval=(400.0, math.inf),
                     size_accel=0.0) for _ in range(frames)]


def _odd() -> list[Estimate]:
    nan, inf = math.nan, math.inf
    return [Estimate(size=nan, size_rate=nan, ttc_frames=nan),
            Estimate(size=10, size_rate=0, ttc_frames=inf, ttc_interval=(inf, inf)),
            Estimate(size=10, size_rate=5, ttc_frames=0.0, contact_in=0.0,
                     ttc_interval=(0.0, 0.0), contact_interval=(0.0, 0.0)),
            Estimate(size=10, size_rate=1, ttc_frames=10, contact_in=None),
            Estimate(size=10, size_rate=1, ttc_frames=10, contact_in=inf,
                     ttc_interval=(5.0, inf), contact_interval=(5.0, inf), size_accel=-3.0),
            Estimate(size=inf, size_rate=inf, ttc_frames=0.0, contact_in=0.0)]


def _run(policy: Policy, stream: list[Estimate], cls: type, check: str) -> list[bool]:
    out = []
    policy.reset()
    for k, est in enumerate(stream):
        try:
            out.append(check_decision(policy.decide(est), f"decide() of '{cls.__name__}'", k))
        except PluginContractError as exc:
            raise fail(cls, check, str(exc)) from None
    return out


def check_policy_builds_from_params(cls: type[Policy], *, params: Params) -> None:
    """Builds from ``{}`` and ``params``; ``get_params()`` rebuilds it; a bad fps is refused."""
    for p in ({}, params):
        obj = cls(FPS, **p)
        if cls(FPS, **obj.get_params()).get_params() != obj.get_params():
            raise fail(cls, "builds_from_params", "get_params() does not round-trip")
    try:
        cls(-1.0)
    except ValueError:
        return
    raise fail(cls, "builds_from_params", "fps=-1 was accepted")


def check_policy_decides_bools(cls: type[Policy], *, params: Params) -> None:
    """Odd estimates (nan, inf, contact now, no interval, 'never') give bools, never raise."""
    _run(cls(FPS, **params), _odd() * 3, cls, "decides_bools")


def check_policy_deterministic(cls: type[Policy], *, params: Params) -> None:
    """reset() makes a second pass over a stream decide exactly as the first."""
    p = cls(FPS, **params)
    stream = approach() + standstill(30) + approach(60, seed=1)
    if _run(p, stream, cls, "deterministic") != _run(p, stream, cls, "deterministic"):
        raise fail(cls, "deterministic", "a second pass after reset() decides differently")


def check_policy_pickles(cls: type[Policy], *, params: Params) -> None:
    """An instance pickles mid-stream and its copy continues identically."""
    p = cls(FPS, **params)
    stream = approach()
    _run(p, stream[:70], cls, "pickles")
    clone = pickle.loads(pickle.dumps(p))
    a = [p.decide(e) for e in stream[70:]]
    b = [clone.decide(e) for e in stream[70:]]
    if a != b:
        raise fail(cls, "pickles", "an unpickled copy decides differently")


def check_policy_warns_before_contact(cls: type[Policy], *, params: Params) -> None:
    """On a constant-speed approach with good estimates it warns at least 1 s before contact."""
    for seed in range(3):
        decisions = _run(cls(FPS, **params), approach(seed=seed), cls, "warns_before_contact")
        first = next((k for k, d in enumerate(decisions) if d), None)
        if first is None or 150 - first < FPS:
            raise fail(cls, "warns_before_contact", f"seed {seed}: first warning at frame "
                       f"{first} of a contact at frame 150 (needed >= {FPS:g} frames before)")


def check_policy_quiet_when_not_approaching(cls: type[Policy], *, params: Params) -> None:
    """A robot standing still (TTC inf, 'never' in the interval) never gets a warning."""
    if any(_run(cls(FPS, **params), standstill(), cls, "quiet_when_not_approaching")):
        raise fail(cls, "quiet_when_not_approaching", "warned while nothing approaches")


def check_policy_random_estimates(cls: type[Policy], *, params: Params) -> None:
    """Random estimates (hypothesis) never raise and always give bools."""
    require("hypothesis")  # a clear line naming the extra when it is missing
    from hypothesis import given, settings
    from hypothesis import strategies as st

    num = st.one_of(st.floats(allow_nan=True), st.floats(-10.0, 1e4))
    ends = st.one_of(st.none(), st.tuples(st.floats(0.0, 1e4), st.floats(0.0, math.inf))
                     .map(lambda t: (min(t), max(t))))
    est = st.builds(lambda s, r, t, c, iv, a: Estimate(
        size=s, size_rate=r, ttc_frames=abs(t), contact_in=c, ttc_interval=iv,
        contact_interval=iv, size_accel=a), num, num, num,
        st.one_of(st.none(), st.floats(0.0, math.inf)), ends, num)

    @settings(max_examples=40, deadline=None, database=None)
    @given(st.lists(est, min_size=1, max_size=40))
    def run(stream: list[Estimate]) -> None:
        _run(cls(FPS, **params), stream, cls, "random_estimates")

    run()


_CHECKS = (check_policy_builds_from_params, check_policy_decides_bools,
           check_policy_deterministic, check_policy_pickles, check_policy_warns_before_contact,
           check_policy_quiet_when_not_approaching, check_policy_random_estimates)


def policy_checks(cls: type[Policy], *, params: Params | None = None,
                  registered: bool = True) -> list[Check]:
    """The checks of a policy class, each a named callable that raises on failure.

    Parameters
    ----------
    cls : type of Policy
        The class under test.
    params : dict, optional
        Documented non-default parameters to build it from as well as ``{}``.
    registered : bool
        Also check that an installed entry point registers the class under its name.
    """
    funcs = ((registered_check("policy"),) if registered else ()) + _CHECKS
    return bind(cls, funcs, params=params or {})
