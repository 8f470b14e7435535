# parameters chosen on the dev split of 'short' by: ttcbench tune configs/short.yaml --trials 10 --out results/tune/short
# (10 trials per stage, seed 0); use: ttcbench run CONFIG --params tuned.yaml
format: 1
suite: short
metric: rte_median
segmenters:
  color:
    open_px: 3
    close_px: 3
  contour:
    block_frac: 0.17337794540855653
    offset: 10.07862271228388
  keypoints:
    rekey_scale: 0.2
    ratio: 0.75
  expansion:
    rekey_scale: 0.02299111975585965
    min_gradient: 3.3945947974832804
  direct:
    rekey_scale: 0.37255667189889924
    min_ncc: 0.3031151276022949
    max_scale_std: 0.005371599405674185
models:
  color/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window: 10
    interval_scale: 2.8078
  color/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.5988
  color/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.02
    jerk: 0.002
    interval_scale: 1.8789
  color/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 0.9211
  color/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 0.7324
  color/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 8.2798
  contour/scalar-kalman:
    sigma_px: 0.9980548646191296
    process_std: 0.011524072650585544
    rate_window: 17
    interval_scale: 2.7582
  contour/cv-kalman:
    sigma_px: 0.6509021267924017
    accel_scale: 0.5767974193490173
    interval_scale: 2.4058
  contour/inverse-kalman:
    sigma_px: 4.7113903792982645
    speed_change: 0.21661182298640422
    jerk: 0.005579900281245438
    interval_scale: 0.5066
  contour/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 0.7467
  contour/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 6.9235
  contour/sysid:
    window: 13
    min_frames: 18
    sv_factor: 2.4882505081248247
    snap: 0.22004554865573983
    interval_scale: 6.1731
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window: 10
    interval_scale: 9.7592
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 59.649
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.02
    jerk: 0.002
    interval_scale: 42.536
  keypoints/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 22.1087
  keypoints/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 13.3036
  keypoints/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 51.5587
  expansion/scalar-kalman:
    sigma_px: 0.4600107725907124
    process_std: 0.05225877187499173
    rate_window: 6
    interval_scale: 6.8782
  expansion/cv-kalman:
    sigma_px: 0.613558243079703
    accel_scale: 7.176799102724378
    interval_scale: 3.2171
  expansion/inverse-kalman:
    sigma_px: 1.546762647318624
    speed_change: 0.12331879629505858
    jerk: 0.047138650215485293
    interval_scale: 4.8989
  expansion/imm:
    sigma_px: 0.8771297026477136
    steady: 0.0264118485528921
    agile: 0.09021967113092111
    jerk: 1.0440845289521465
    hold_s: 9.603564000555753
    regime_s: 4.192198473692018
    interval_scale: 5.0119
  expansion/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 2.8313
  expansion/sysid:
    window: 15
    min_frames: 8
    sv_factor: 8.527319199525984
    snap: 0.07558138587171538
    interval_scale: 4.5267
  direct/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window: 10
    interval_scale: 1.9195
  direct/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 1.3171
  direct/inverse-kalman:
    sigma_px: 1.460886250439166
    speed_change: 0.009113430008486476
    jerk: 0.03588049361297171
    interval_scale: 3.1602
  direct/imm:
    sigma_px: 2.5619431312083165
    steady: 0.0025259600590738147
    agile: 0.07363532931378021
    jerk: 0.07247166038547777
    hold_s: 4.196533629986424
    regime_s: 0.5171023231418117
    interval_scale: 2.1031
  direct/arima:
    min_frames: 17
    trend_memory_s: 2.948768352721116
    interval_scale: 2.6282
  direct/sysid:
    window: 27
    min_frames: 21
    sv_factor: 13.570810304852467
    snap: 0.05028282667912312
    interval_scale: 5.5044
