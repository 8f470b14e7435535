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
    block_frac: 0.3
    offset: 25.0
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
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 0.946
    interval_scale_by_ttc:
    - 0.9558
    - 0.9558
    - 0.7287
    - 0.7287
  contour/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 2.265
    interval_scale_by_ttc:
    - 0.2134
    - 0.2134
    - 0.7494
    - 1.0123
  contour/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.7965
    interval_scale_by_ttc:
    - 0.6242
    - 0.6242
    - 0.7446
    - 4.5898
  contour/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 0.8767
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.3387
    - 1.3387
  contour/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 0.509
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  contour/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 8.3603
    interval_scale_by_ttc:
    - 1.0869
    - 1.0869
    - 0.0337
    - 0.0337
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.5599
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 0.5519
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
    interval_scale: 0.4242
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/arima:
    min_frames: 15
    trend_memory_s: 0.33
  keypoints/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
  expansion/scalar-kalman:
    sigma_px: 0.4600107725907124
    process_std: 0.05225877187499173
    rate_window_s: 0.15250142368921407
    interval_scale: 3.816
    interval_scale_by_ttc:
    - 0.6923
    - 0.6923
    - 0.172
    - 1.1345
  expansion/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 6.4605
    interval_scale_by_ttc:
    - 0.2741
    - 0.2741
    - 0.2164
    - 1.0476
  expansion/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 9.1094
    interval_scale_by_ttc:
    - 0.3887
    - 0.3887
    - 0.0916
    - 1.2183
  expansion/imm:
    sigma_px: 1.065305700762157
    steady: 0.011771921991309053
    agile: 0.7475641384124312
    jerk: 1.3648416871124986
    hold_s: 11.984216098088682
    regime_s: 4.180914725389655
    interval_scale: 2.7066
    interval_scale_by_ttc:
    - 0.3772
    - 0.3772
    - 0.1752
    - 1.5919
  expansion/arima:
    min_frames: 10
    trend_memory_s: 0.1362744362392789
    interval_scale: 4.9229
    interval_scale_by_ttc:
    - 0.1823
    - 0.1823
    - 0.1085
    - 1.3289
  expansion/sysid:
    window: 14
    min_frames: 9
    sv_factor: 9.274022900499398
    snap: 0.06533821794305525
    interval_scale: 4.7521
    interval_scale_by_ttc:
    - 0.4573
    - 0.4573
    - 0.2611
    - 1.3416
  direct/scalar-kalman:
    sigma_px: 0.7472202533866773
    process_std: 0.05529128792127001
    rate_window_s: 0.11237134589440431
    interval_scale: 1.4976
    interval_scale_by_ttc:
    - 1.1002
    - 1.1002
    - 0.9273
    - 0.9273
  direct/cv-kalman:
    sigma_px: 3.3800302438391627
    accel_scale: 18.187981007086677
    interval_scale: 0.2937
    interval_scale_by_ttc:
    - 0.9631
    - 0.9631
    - 0.9463
    - 1.8198
  direct/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.1533
    interval_scale_by_ttc:
    - 1.2227
    - 1.2227
    - 0.8383
    - 1.4369
  direct/imm:
    sigma_px: 1.01632122137892
    steady: 0.030460659301173015
    agile: 0.054321921951577846
    jerk: 0.23681984571421721
    hold_s: 1.463014108367191
    regime_s: 2.5207068485665176
    interval_scale: 1.3623
    interval_scale_by_ttc:
    - 1.5454
    - 1.5454
    - 0.6417
    - 1.0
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
    window: 42
    min_frames: 19
    sv_factor: 6.223989106661634
    snap: 0.16088574038834005
    interval_scale: 10.1141
    interval_scale_by_ttc:
    - 1.3303
    - 1.3303
    - 0.2446
    - 0.2446
