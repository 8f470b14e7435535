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
    rekey_scale: 0.02134198832067715
    min_gradient: 4.7089857340105175
  direct:
    rekey_scale: 0.11972349162466982
    min_ncc: 0.3044930488337775
    max_scale_std: 0.007306216502562087
models:
  color/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 1.4998
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  color/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.6395
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  color/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.0484
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  color/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 0.9496
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  color/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 0.4847
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  color/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 9.0893
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  contour/scalar-kalman:
    sigma_px: 0.2490224497443222
    process_std: 0.02805106528933168
    rate_window_s: 0.20394456030007851
    interval_scale: 1.4335
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  contour/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.6767
    interval_scale_by_ttc:
    - 0.8667
    - 0.8667
    - 1.5335
    - 17.5811
  contour/inverse-kalman:
    sigma_px: 0.6834467230347655
    speed_change: 0.167086845570411
    jerk: 0.13723799040611415
    interval_scale: 1.2367
    interval_scale_by_ttc:
    - 0.8793
    - 0.8793
    - 3.931
    - 0.4908
  contour/imm:
    sigma_px: 0.35982225499308795
    steady: 0.003600671632783745
    agile: 0.09402003473865829
    jerk: 2.460109408594578
    hold_s: 7.347606521034649
    regime_s: 1.0966305033966044
    interval_scale: 0.7587
    interval_scale_by_ttc:
    - 0.9647
    - 0.9647
    - 1.2648
    - 1.2648
  contour/arima:
    min_frames: 22
    trend_memory_s: 0.16322664866491404
    interval_scale: 1.8142
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  contour/sysid:
    window: 13
    min_frames: 18
    sv_factor: 2.4882505081248247
    snap: 0.22004554865573983
    interval_scale: 1.8506
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 17.3102
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 145.7303
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 21.9352
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 26.7231
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 83.6227
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 83.6227
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  expansion/scalar-kalman:
    sigma_px: 1.6672086752405861
    process_std: 0.12340363325955078
    rate_window_s: 0.15949964177939266
    interval_scale: 3.2288
    interval_scale_by_ttc:
    - 0.8186
    - 0.8186
    - 0.108
    - 0.7184
  expansion/cv-kalman:
    sigma_px: 0.4377993692303747
    accel_scale: 1.0384405173397988
    interval_scale: 6.3864
    interval_scale_by_ttc:
    - 0.2817
    - 0.2817
    - 0.2815
    - 0.9263
  expansion/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 56.5505
    interval_scale_by_ttc:
    - 0.0721
    - 0.0721
    - 0.0117
    - 1.0
  expansion/imm:
    sigma_px: 1.228526452388179
    steady: 0.002675955053965958
    agile: 0.06970708422195765
    jerk: 0.9286282190731362
    hold_s: 2.4832271785610525
    regime_s: 0.6897556658841355
    interval_scale: 5.0714
    interval_scale_by_ttc:
    - 0.7333
    - 0.7333
    - 0.1268
    - 1.1211
  expansion/arima:
    min_frames: 28
    trend_memory_s: 0.12083216373965848
    interval_scale: 3.8046
    interval_scale_by_ttc:
    - 0.2249
    - 0.2249
    - 0.1105
    - 1.0
  expansion/sysid:
    window: 14
    min_frames: 9
    sv_factor: 9.274022900499398
    snap: 0.06533821794305525
    interval_scale: 3.4113
    interval_scale_by_ttc:
    - 0.6553
    - 0.6553
    - 0.3764
    - 2.3213
  direct/scalar-kalman:
    sigma_px: 0.7472202533866773
    process_std: 0.05529128792127001
    rate_window_s: 0.11237134589440431
    interval_scale: 1.4053
    interval_scale_by_ttc:
    - 1.1284
    - 1.1284
    - 0.7925
    - 0.7925
  direct/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 1.0724
    interval_scale_by_ttc:
    - 1.0437
    - 1.0437
    - 0.999
    - 1.5805
  direct/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.1533
    interval_scale_by_ttc:
    - 1.2227
    - 1.2227
    - 0.8252
    - 0.8252
  direct/imm:
    sigma_px: 1.01632122137892
    steady: 0.030460659301173015
    agile: 0.054321921951577846
    jerk: 0.23681984571421721
    hold_s: 1.463014108367191
    regime_s: 2.5207068485665176
    interval_scale: 1.5591
    interval_scale_by_ttc:
    - 1.3504
    - 1.3504
    - 0.829
    - 0.829
  direct/arima:
    min_frames: 18
    trend_memory_s: 0.14397396352111588
    interval_scale: 0.6106
    interval_scale_by_ttc:
    - 1.6517
    - 1.6517
    - 0.9204
    - 0.9204
  direct/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 12.1601
    interval_scale_by_ttc:
    - 1.3203
    - 1.3203
    - 0.292
    - 0.292
