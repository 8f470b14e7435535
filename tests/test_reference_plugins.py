"""The reference plugins the core's tests run on honour the contract themselves."""


from ttcbench.testing import model_conformance, segmenter_conformance
from ttcbench_reference import InverseLine, Saturated, SlowLine

test_saturated = segmenter_conformance(Saturated)
test_inverse_line = model_conformance(InverseLine, params={"window": 5})
test_slow_line = model_conformance(SlowLine, params={"delay_ms": 0})
