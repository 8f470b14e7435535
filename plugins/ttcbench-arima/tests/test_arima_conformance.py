from ttcbench.testing import model_conformance
from ttcbench_arima import ArimaModel

test_arima = model_conformance(
    ArimaModel, params={"refit_every": 10, "transform": "angle"},
    expected_failures={
        "intervals": "its trend may change within a third of a second (trend_memory_s): at "
                     "the kit's TTCs of 3-10 s its rate interval reaches 'not approaching' on "
                     "most frames (median relative width inf)"})
