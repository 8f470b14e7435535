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
    rekey_scale: 0.08271949971292702
    min_ncc: 0.5671034277898506
    max_scale_std: 0.0170436494550437
models:
  color/scalar-kalman:
    sigma_px: 2.011330664288816
    process_std: 0.1836632085126844
    rate_window: 15
    interval_scale: 0.1938
  color/inverse-kalman:
    sigma_px: 4.474596251593782
    speed_change: 0.011712137411729329
    jerk: 0.004318090870369696
    interval_scale: 0.0742
  color/imm:
    sigma_px: 0.8721478197775969
    steady: 0.006231699654586801
    agile: 0.10042062721951987
    jerk: 1.0630176257915547
    hold_s: 13.252322592395313
    regime_s: 2.838632792703531
    interval_scale: 0.3362
  direct/scalar-kalman:
    sigma_px: 3.044052244286947
    process_std: 0.006045827020233689
    rate_window: 25
    interval_scale: 3.384
  direct/inverse-kalman:
    sigma_px: 4.729756040270772
    speed_change: 0.006550713283224909
    jerk: 0.0003793962276301472
    interval_scale: 1.0721
  direct/imm:
    sigma_px: 2.0295063422074757
    steady: 0.004976387570255501
    agile: 0.3971573344322896
    jerk: 0.2562060161526789
    hold_s: 16.176056426455553
    regime_s: 2.051742648070696
    interval_scale: 1.6796
