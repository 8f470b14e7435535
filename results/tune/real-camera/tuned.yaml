# parameters chosen on the dev split of 'real-camera' by: ttcbench tune configs/real-camera.yaml --trials 10 --out results/tune/real-camera
# (10 trials per stage, seed 0); use: ttcbench run CONFIG --params tuned.yaml
format: 1
suite: real-camera
metric: rte_median_range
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
    rekey_scale: 0.11972349162466982
    min_ncc: 0.3044930488337775
    max_scale_std: 0.007306216502562087
models:
  color/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window: 10
    interval_scale: 7.6421
  color/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 2.1429
  color/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.02
    jerk: 0.002
    interval_scale: 2.9662
  color/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 1.22
  color/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 1.3223
  color/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 6.7833
  contour/scalar-kalman:
    sigma_px: 1.268741719151732
    process_std: 0.009347036950028711
    rate_window: 5
    interval_scale: 3.7245
  contour/cv-kalman:
    sigma_px: 4.399141941179797
    accel_scale: 22.595488920773935
    interval_scale: 0.2338
  contour/inverse-kalman:
    sigma_px: 0.9531008235178781
    speed_change: 0.07311865580576223
    jerk: 0.000757422554724909
    interval_scale: 15.7833
  contour/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 1.617
  contour/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 7.1976
  contour/sysid:
    window: 56
    min_frames: 16
    sv_factor: 4.352635699273428
    snap: 0.2907123352125531
    interval_scale: 9.191
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window: 10
    interval_scale: 30.0274
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 25.8226
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.02
    jerk: 0.002
    interval_scale: 25.3297
  keypoints/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 30.2925
  keypoints/arima:
    min_frames: 15
    trend_memory_s: 0.33
  keypoints/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 165.8343
  expansion/scalar-kalman:
    sigma_px: 0.4600107725907124
    process_std: 0.05225877187499173
    rate_window: 6
    interval_scale: 3.009
  expansion/cv-kalman:
    sigma_px: 0.8461472079795261
    accel_scale: 7.134092629519266
    interval_scale: 2.4926
  expansion/inverse-kalman:
    sigma_px: 0.27124259166118303
    speed_change: 0.027499109911496667
    jerk: 0.0006406605454687886
    interval_scale: 2.586
  expansion/imm:
    sigma_px: 0.284429453719748
    steady: 0.040014416829011065
    agile: 0.20893974197711543
    jerk: 0.20279886093642976
    hold_s: 9.825037488821605
    regime_s: 0.9216352076144643
    interval_scale: 1.2287
  expansion/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 1.4983
  expansion/sysid:
    window: 12
    min_frames: 29
    sv_factor: 2.904885184835888
    snap: 0.020818442455015535
    interval_scale: 4.9683
  direct/scalar-kalman:
    sigma_px: 0.7472202533866773
    process_std: 0.05529128792127001
    rate_window: 4
    interval_scale: 1.3316
  direct/cv-kalman:
    sigma_px: 1.9186035976079123
    accel_scale: 12.37533019929097
    interval_scale: 0.973
  direct/inverse-kalman:
    sigma_px: 1.170067375978253
    speed_change: 0.05413909199541421
    jerk: 0.012481493051610682
    interval_scale: 1.4153
  direct/imm:
    sigma_px: 1.01632122137892
    steady: 0.030460659301173015
    agile: 0.054321921951577846
    jerk: 0.23681984571421721
    hold_s: 1.463014108367191
    regime_s: 2.5207068485665176
    interval_scale: 1.0634
  direct/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 1.6805
  direct/sysid:
    window: 58
    min_frames: 29
    sv_factor: 4.339786830826793
    snap: 0.02534613292553018
    interval_scale: 9.5613
