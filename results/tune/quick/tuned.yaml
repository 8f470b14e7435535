# parameters chosen on the dev split of 'quick' by: ttcbench tune configs/quick.yaml --trials 20 --out results/tune/quick
# (20 trials per stage, seed 0); use: ttcbench run CONFIG --params tuned.yaml
format: 1
suite: quick
metric: rte_median_1_3s
segmenters:
  color:
    open_px: 0
    close_px: 0
  direct:
    rekey_scale: 0.08729442524502219
    min_ncc: 0.5585719074066609
    max_scale_std: 0.019837111331978352
models:
  color/scalar-kalman:
    sigma_px: 0.44705383851409414
    process_std: 0.17895061257038206
    rate_window_s: 0.5757453892141847
    interval_scale: 0.7645
    interval_scale_by_ttc:
    - 1.0338
    - 1.0338
    - 1.0
    - 1.0
  color/inverse-kalman:
    sigma_px: 4.474596251593782
    speed_change: 0.05856068705864665
    jerk: 0.754404906364779
    interval_scale: 0.075
    interval_scale_by_ttc:
    - 1.0856
    - 1.0856
    - 0.9869
    - 0.9869
  color/imm:
    sigma_px: 0.8721478197775969
    steady: 0.006231699654586801
    agile: 0.10042062721951987
    jerk: 1.0630176257915547
    hold_s: 13.252322592395313
    regime_s: 2.838632792703531
    interval_scale: 0.3362
    interval_scale_by_ttc:
    - 1.1372
    - 1.1372
    - 0.8046
    - 0.8046
  direct/scalar-kalman:
    sigma_px: 2.434997682995418
    process_std: 0.03663821016649353
    rate_window_s: 1.8106306803130146
    interval_scale: 0.9041
    interval_scale_by_ttc:
    - 1.0557
    - 1.0557
    - 0.7041
    - 1.2924
  direct/inverse-kalman:
    sigma_px: 4.759487027742092
    speed_change: 0.017627142114176996
    jerk: 0.04179756698932
    interval_scale: 1.0309
    interval_scale_by_ttc:
    - 1.4342
    - 1.4342
    - 0.2275
    - 0.4962
  direct/imm:
    sigma_px: 2.029506342207476
    steady: 0.004976387570255501
    agile: 0.3971573344322896
    jerk: 0.2562060161526789
    hold_s: 16.176056426455553
    regime_s: 2.051742648070696
    interval_scale: 1.8238
    interval_scale_by_ttc:
    - 1.6756
    - 1.6756
    - 0.1667
    - 0.3692
