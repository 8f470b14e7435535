"""Plugins of every kind that fail where their ``fault`` parameter says, the way third-party
code fails: a raise, ``sys.exit``, ``os._exit``, a hang, a print.

``fault: none`` makes each one work, so one config can hold good and bad instances. With
``TTCBENCH_FAULT_KINDS_PRINT`` set the module prints a line when it is imported.
"""

import math
import os
import sys
import time
from typing import Literal

import numpy as np

from ttcbench import (
    Camera,
    Detection,
    Estimate,
    GroundTruth,
    Params,
    Policy,
    Segmenter,
    SizeModel,
    SizeModelParams,
    Source,
    Target,
    hookimpl,
)

if os.environ.get("TTCBENCH_FAULT_KINDS_PRINT"):  # the hostile catalog's; other tests count lines
    print("ttcbench-fault-kinds: a line printed at import")

HOW = Literal["none", "raise", "exit", "os-exit", "hang"]


def _fail(how: str, where: str) -> None:
    if how == "raise":
        raise RuntimeError(f"fault-kinds: raised in {where}")
    if how == "exit":
        sys.exit(5)
    if how == "os-exit":
        os._exit(7)
    if how == "hang":
        time.sleep(86400)


class FaultSourceParams(Params):
    fault: HOW = "none"
    at: Literal["init", "camera", "target", "frames", "ground_truth", "notes",
                "fingerprint"] = "frames"
    frames: int = 30
    truth: Literal["good", "negative", "short"] = "good"


class FaultSource(Source):
    """A red square approaching at constant speed (TTC 40 frames at frame 0)."""

    name = "fault-source"
    Params = FaultSourceParams

    def __init__(self, base_dir=".", **params):
        super().__init__(base_dir, **params)
        self._at("init")

    def _at(self, where):
        if self.params.at == where:
            _fail(self.params.fault, f"the source's {where}")

    @property
    def camera(self):
        self._at("camera")
        return Camera(focal_px=300.0, fps=10.0, width=160, height=120)

    @property
    def target(self):
        self._at("target")
        return Target(color="red")

    def __len__(self):
        return self.params.frames

    def _ttc(self):
        return 40.0 - np.arange(self.params.frames)

    def frames(self):
        for k, ttc in enumerate(self._ttc()):
            if k == 3:
                self._at("frames")
            img = np.full((120, 160, 3), 200, np.uint8)
            half = round(400.0 / ttc)
            img[60 - half:60 + half, 80 - half:80 + half] = (30, 30, 220)
            yield img

    def ground_truth(self):
        self._at("ground_truth")
        ttc = self._ttc()
        if self.params.truth == "negative":
            ttc = -ttc
        elif self.params.truth == "short":
            ttc = ttc[:-5]
        return GroundTruth(ttc_frames=ttc, collision_frame=np.full(len(ttc), 40.0))

    def notes(self):
        self._at("notes")
        return []

    def fingerprint(self):
        self._at("fingerprint")
        return super().fingerprint()


class FaultPolicyParams(Params):
    fault: HOW = "none"
    at: Literal["init", "reset", "decide"] = "decide"


class FaultPolicy(Policy):
    """Warns under 20 frames to contact, failing where it is told to."""

    name = "fault-policy"
    Params = FaultPolicyParams

    def __init__(self, fps=30.0, **params):
        super().__init__(fps, **params)
        if self.params.at == "init":
            _fail(self.params.fault, "the policy's constructor")

    def reset(self):
        if getattr(self, "params", None) is not None and self.params.at == "reset":
            _fail(self.params.fault, "the policy's reset")
        self.k = 0

    def decide(self, est):
        self.k += 1
        if self.params.at == "decide" and self.k == 3:
            _fail(self.params.fault, "the policy's decide")
        return bool(est.ttc_frames < 20)


class FaultSegmenterParams(Params):
    fault: HOW = "none"


class FaultSegmenter(Segmenter):
    """Fails at construction; else the red pixels' rows."""

    name = "fault-segmenter"
    Params = FaultSegmenterParams

    def __init__(self, target=None, **params):
        super().__init__(target, **params)
        _fail(self.params.fault, "the segmenter's constructor")

    def segment(self, frame):
        red = (frame[..., 2] > 150) & (frame[..., 1] < 100)
        rows = np.flatnonzero(red.any(axis=1))
        if rows.size == 0:
            return None
        cols = np.flatnonzero(red.any(axis=0))
        w, h = float(cols[-1] - cols[0] + 1), float(rows[-1] - rows[0] + 1)
        return Detection(bbox=(float(cols[0]), float(rows[0]), w, h), area=float(red.sum()),
                         size=h)


class FaultModelParams(SizeModelParams):
    fault: HOW = "none"


class FaultModel(SizeModel):
    """Fails at construction; else a two-point TTC."""

    name = "fault-model"
    Params = FaultModelParams

    def __init__(self, camera, **params):
        super().__init__(camera, **params)
        _fail(self.params.fault, "the model's constructor")

    def reset(self):
        self.last = math.nan

    def update(self, z):
        size = math.nan if z is None else z.size
        rate, self.last = size - self.last, size
        ttc = size / rate if rate > 0 else math.inf
        return Estimate(size=size, size_rate=rate, ttc_frames=ttc)

    def forecast(self, steps):
        return np.full(steps, np.nan)


@hookimpl
def ttcbench_sources():
    return [FaultSource]


@hookimpl
def ttcbench_policies():
    return [FaultPolicy]


@hookimpl
def ttcbench_segmenters():
    return [FaultSegmenter]


@hookimpl
def ttcbench_size_models():
    return [FaultModel]
