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
    rekey_scale: 0.05
    min_gradient: 4.0
  direct:
    rekey_scale: 0.2
    min_ncc: 0.5
    max_scale_std: 0.01
models:
  color/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 1.1943
  color/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.5988
  color/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.1438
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
    interval_scale: 0.6578
  color/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 8.2798
  contour/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 4.4841
  contour/cv-kalman:
    sigma_px: 0.6509021267924017
    accel_scale: 0.5767974193490173
    interval_scale: 2.4058
  contour/inverse-kalman:
    sigma_px: 0.2750149616424995
    speed_change: 0.07146340728238831
    jerk: 0.05880379084649739
    interval_scale: 1.3008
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
    interval_scale: 2.0971
  contour/sysid:
    window: 13
    min_frames: 18
    sv_factor: 2.4882505081248247
    snap: 0.22004554865573983
    interval_scale: 1.8376
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 4.3645
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 59.649
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 21.1889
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
    sigma_px: 1.6672086752405861
    process_std: 0.12340363325955078
    rate_window_s: 0.15949964177939266
    interval_scale: 11.6151
  expansion/cv-kalman:
    sigma_px: 0.8461472079795261
    accel_scale: 7.134092629519266
    interval_scale: 4.0538
  expansion/inverse-kalman:
    sigma_px: 1.546762647318624
    speed_change: 0.616593981475293
    jerk: 7.5581598049138154
    interval_scale: 5.0802
  expansion/imm:
    sigma_px: 0.8771297026477136
    steady: 0.0264118485528921
    agile: 0.09021967113092111
    jerk: 1.0440845289521465
    hold_s: 9.603564000555753
    regime_s: 4.192198473692018
    interval_scale: 5.139
  expansion/arima:
    min_frames: 10
    trend_memory_s: 0.1362744362392789
    interval_scale: 2.2252
  expansion/sysid:
    window: 15
    min_frames: 8
    sv_factor: 8.527319199525984
    snap: 0.07558138587171538
    interval_scale: 7.6696
  direct/scalar-kalman:
    sigma_px: 0.7472202533866773
    process_std: 0.05529128792127001
    rate_window_s: 0.11237134589440431
    interval_scale: 1.163
  direct/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 1.0246
  direct/inverse-kalman:
    sigma_px: 3.051681516712227
    speed_change: 0.010795921683945407
    jerk: 0.28492122357895816
    interval_scale: 3.113
  direct/imm:
    sigma_px: 2.008511698004063
    steady: 0.0023482568036259765
    agile: 0.8355699573294004
    jerk: 0.5790428810754479
    hold_s: 5.37816698483083
    regime_s: 3.4094324880357427
    interval_scale: 0.7489
  direct/arima:
    min_frames: 18
    trend_memory_s: 0.14397396352111588
    interval_scale: 0.887
  direct/sysid:
    window: 54
    min_frames: 16
    sv_factor: 13.32252733582123
    snap: 0.183945898830004
    interval_scale: 6.8545
