from ttcbench.testing import model_conformance
from ttcbench_sysid import SysIdModel

test_sysid = model_conformance(SysIdModel, params={"window": 45, "max_order": 4})
