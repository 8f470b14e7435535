from ttcbench.testing import model_conformance
from ttcbench_kalman import CVKalman, ImmKalman, InverseKalman, ScalarKalman

test_scalar_kalman = model_conformance(ScalarKalman, params={"rate_window_s": 0.5},
                                       noiseless_params={"sigma_px": 0.01})
test_cv_kalman = model_conformance(CVKalman, params={"accel_scale": 1.0},
                                   noiseless_params={"sigma_px": 0.01})
test_inverse_kalman = model_conformance(InverseKalman, params={"motion": "ca"})
test_inverse_kalman_ca = model_conformance(InverseKalman, params={"motion": "ca"},
                                           noiseless_params={"motion": "ca"})

test_imm = model_conformance(ImmKalman, params={"regime_s": 1.0},
                             noiseless_params={"sigma_px": 0.01})
test_inverse_adaptive = model_conformance(InverseKalman, params={"adaptive": True},
                                          noiseless_params={"sigma_px": 0.01,
                                                            "adaptive": True})
test_imm_learnt_noise = model_conformance(ImmKalman, params={"noise": "learnt"},
                                          noiseless_params={"sigma_px": 0.01,
                                                            "noise": "learnt"})
test_imm_fixed_noise = model_conformance(ImmKalman, params={"noise": "fixed"})
