from ttcbench.testing import model_conformance
from ttcbench_arima import ArimaModel

test_arima = model_conformance(ArimaModel, params={"refit_every": 10, "transform": "angle"})
