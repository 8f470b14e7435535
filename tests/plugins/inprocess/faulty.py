"""Faulty third-party plugins: models that raise or return a negative TTC, policies that raise
or return a non-bool, and a policy that counts the frames it saw."""

import math
import os
import sys
import time

import numpy as np

from ttcbench import Estimate, Params, Policy, SizeModel, hookimpl


class Crashes(SizeModel):
    """Raises on frame 15."""

    name = "crashes"

    def reset(self):
        self.k = 0

    def update(self, z):
        self.k += 1
        if self.k == 15:
            raise RuntimeError("boom on frame 15")
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.inf)

    def forecast(self, steps):
        return np.full(steps, np.nan)


class Negative(Crashes):
    """Returns a negative TTC."""

    name = "negative"

    def update(self, z):
        return Estimate(size=1.0, size_rate=1.0, ttc_frames=-3.0)


@hookimpl
def ttcbench_size_models():
    return [Crashes, Negative]


class PolicyCrashes(Policy):
    """Raises on its 10th frame."""

    name = "policy-crashes"

    def reset(self):
        self.k = 0

    def decide(self, est):
        self.k += 1
        if self.k == 10:
            raise RuntimeError("policy boom")
        return False


class Maybe(Policy):
    """Returns a string."""

    name = "maybe"

    def decide(self, est):
        return "maybe"


class Always(Policy):
    """Warns on every frame with a TTC."""

    name = "always"

    def decide(self, est):
        return bool(est.ttc_frames == est.ttc_frames)


class MisbehavesParams(Params):
    how: str = "exit-decide"


class Misbehaves(Policy):
    """Misbehaves as its ``how`` parameter says: at construction, in reset or in decide."""

    name = "misbehaves"
    Params = MisbehavesParams

    def __init__(self, fps=30.0, **params):
        how = params.get("how", "exit-decide")
        if how == "exit-init":
            sys.exit(6)
        if how == "raise-init":
            raise RuntimeError("cannot start")
        super().__init__(fps, **params)

    def reset(self):
        how = getattr(self, "params", None) and self.params.how
        if how == "exit-reset":
            sys.exit(5)
        if how == "raise-reset":
            raise KeyError("state")

    def decide(self, est):
        how = self.params.how
        if how == "os-exit":
            os._exit(7)
        if how == "hang":
            time.sleep(3600)
        if how == "print":
            print("policy chatter")
        if how == "exit-decide":
            sys.exit(3)
        return False


@hookimpl
def ttcbench_policies():
    return [PolicyCrashes, Maybe, Always, Misbehaves]
