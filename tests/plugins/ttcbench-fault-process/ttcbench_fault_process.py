"""Size models that misbehave as processes do: hang, hang past signals or holding the GIL, die,
print.

Each misbehaves only on sequences of a 25 fps camera, so one config holds sequences where it
works (any other rate) and sequences where it does not.
"""

import math
import os
import re
import signal
import time

import numpy as np

from ttcbench import Estimate, SizeModel, hookimpl


class _Base(SizeModel):
    def reset(self):
        self.k = 0

    def forecast(self, steps):
        return np.full(steps, np.nan)

    def _act(self):
        raise NotImplementedError

    def update(self, z):
        self.k += 1
        if self.k == 5 and self.camera.fps == 25:
            self._act()
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)


class Hangs(_Base):
    """Sleeps for a day on frame 5 (interruptible: Python code)."""

    name = "hangs"

    def _act(self):
        time.sleep(86400)


class HangsHard(_Base):
    """Blocks SIGALRM, then sleeps for a day on frame 5 (as native code stuck in a loop)."""

    name = "hangs-hard"

    def _act(self):
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
        time.sleep(86400)


class HoldsGil(_Base):
    """A catastrophic regular expression on frame 5: hours in C, holding the GIL throughout."""

    name = "holds-gil"

    def _act(self):
        re.match(r"(a+)+$", "a" * 40 + "b")


class Dies(_Base):
    """Ends its process with os._exit(7) on frame 5 (as a segfault or an OOM kill would)."""

    name = "dies"

    def _act(self):
        os._exit(7)


class Interrupts(_Base):
    """Raises KeyboardInterrupt on frame 5, as if it were the user's Ctrl-C."""

    name = "interrupts"

    def _act(self):
        raise KeyboardInterrupt


class Prints(_Base):
    """Prints to stdout on every frame."""

    name = "prints"

    def update(self, z):
        print("PLUGIN NOISE on stdout")
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)


@hookimpl
def ttcbench_size_models():
    return [Hangs, HangsHard, HoldsGil, Dies, Interrupts, Prints]
