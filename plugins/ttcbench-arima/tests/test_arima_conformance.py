from ttcbench.testing import model_conformance
from ttcbench_arima import ArimaModel

test_arima = model_conformance(
    ArimaModel, params={"refit_every": 10, "transform": "angle"},
    expected_failures={
        "intervals": "the fitted ARIMA(0, 2, 1) is a random walk about a slow trend: on the "
                     "kit's far, small obstacle the upper edge of its forecast band does not "
                     "reach contact on most frames ('never' stays within the interval)",
        "not_approaching": "the trend is fixed at each refit (every 30 frames, on 150): after "
                           "a stop it keeps forecasting a distant contact for 1-2 s"})
