"""The conformance kit on the four built-in policies."""

from ttcbench.testing import policy_conformance
from ttcbench_policies import Hysteresis, Probabilistic, StopAware, Threshold

test_threshold = policy_conformance(Threshold, params={"ttc_s": 3.0, "on": "contact"})
test_hysteresis = policy_conformance(Hysteresis, params={"on_s": 1.5, "off_s": 2.0,
                                                         "min_on_s": 1.0})
test_probabilistic = policy_conformance(Probabilistic, params={"p": 0.5})
test_stop_aware = policy_conformance(StopAware, params={"always_s": 1.0, "window_s": 0.3})
