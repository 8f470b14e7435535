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
    rekey_scale: 0.17022645101903355
    min_ncc: 0.6488644122986353
    max_scale_std: 0.0049341318473049645
models:
  color/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
    interval_scale: 0.6515
    interval_scale_by_ttc:
    - 1.0195
    - 1.0195
    - 1.0195
    - 1.0
  color/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 2.1429
    interval_scale_by_ttc:
    - 0.1398
    - 0.1398
    - 0.1398
    - 1.0886
  color/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.732
    interval_scale_by_ttc:
    - 0.9046
    - 0.9046
    - 0.9046
    - 1.022
  color/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 1.1874
    interval_scale_by_ttc:
    - 0.7155
    - 0.7155
    - 0.7155
    - 1.1256
  color/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 0.8078
    interval_scale_by_ttc:
    - 0.6457
    - 0.6457
    - 0.6457
    - 1.2412
  color/sysid:
    window: 30
    min_frames: 10
    sv_factor: 5.0
    snap: 0.1
    interval_scale: 6.7833
    interval_scale_by_ttc:
    - 1.0687
    - 1.0687
    - 1.0687
    - 0.7537
  contour/scalar-kalman:
    sigma_px: 0.9980548646191296
    process_std: 0.011524072650585544
    rate_window_s: 0.48927266950240916
    interval_scale: 2.1741
    interval_scale_by_ttc:
    - 1.1959
    - 1.1959
    - 0.9733
    - 0.5224
  contour/cv-kalman:
    sigma_px: 4.399141941179797
    accel_scale: 22.595488920773935
    interval_scale: 0.2338
    interval_scale_by_ttc:
    - 0.5486
    - 0.5486
    - 0.5486
    - 1.048
  contour/inverse-kalman:
    sigma_px: 4.7113903792982645
    speed_change: 1.0830591149320212
    jerk: 0.9659208692640755
    interval_scale: 0.7545
    interval_scale_by_ttc:
    - 0.1052
    - 0.1052
    - 0.2144
    - 1.3673
  contour/imm:
    sigma_px: 0.41
    steady: 0.01
    agile: 0.3
    jerk: 0.5
    hold_s: 5.0
    regime_s: 2.0
    interval_scale: 1.617
    interval_scale_by_ttc:
    - 0.2358
    - 0.2358
    - 0.2717
    - 1.1901
  contour/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 1.941
    interval_scale_by_ttc:
    - 0.2246
    - 0.2246
    - 1.9982
    - 0.9697
  contour/sysid:
    window: 24
    min_frames: 29
    sv_factor: 2.8827761002775705
    snap: 0.15304017009949664
    interval_scale: 4.125
    interval_scale_by_ttc:
    - 0.7752
    - 0.7752
    - 1.3206
    - 0.4429
  keypoints/scalar-kalman:
    sigma_px: 1.0
    process_std: 0.02
    rate_window_s: 0.33
  keypoints/cv-kalman:
    sigma_px: 1.0
    accel_scale: 3.0
    interval_scale: 0.4483
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
  keypoints/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 0.4468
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
    interval_scale: 0.2506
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
    sigma_px: 2.0521480624059927
    process_std: 0.10555637282367117
    rate_window_s: 1.278990378563006
    interval_scale: 3.9449
    interval_scale_by_ttc:
    - 0.2739
    - 0.2739
    - 0.56
    - 1.0843
  expansion/cv-kalman:
    sigma_px: 0.8461472079795261
    accel_scale: 7.134092629519266
    interval_scale: 2.4926
    interval_scale_by_ttc:
    - 1.1777
    - 1.1777
    - 0.8635
    - 1.4681
  expansion/inverse-kalman:
    sigma_px: 0.5315757511377874
    speed_change: 0.036311896471140664
    jerk: 0.367060322432698
    interval_scale: 1.851
    interval_scale_by_ttc:
    - 1.2516
    - 1.2516
    - 0.3116
    - 1.3011
  expansion/imm:
    sigma_px: 0.284429453719748
    steady: 0.040014416829011065
    agile: 0.20893974197711543
    jerk: 0.20279886093642976
    hold_s: 9.825037488821605
    regime_s: 0.9216352076144643
    interval_scale: 1.2792
    interval_scale_by_ttc:
    - 0.5964
    - 0.5964
    - 0.5135
    - 1.1193
  expansion/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 1.0558
    interval_scale_by_ttc:
    - 0.2395
    - 0.2395
    - 0.5678
    - 1.4776
  expansion/sysid:
    window: 14
    min_frames: 9
    sv_factor: 9.274022900499398
    snap: 0.06533821794305525
    interval_scale: 3.8679
    interval_scale_by_ttc:
    - 0.7708
    - 0.7708
    - 1.1121
    - 0.9982
  direct/scalar-kalman:
    sigma_px: 0.8310956615638317
    process_std: 0.020956344022000233
    rate_window_s: 0.589565649858302
    interval_scale: 1.2209
    interval_scale_by_ttc:
    - 1.1015
    - 1.1015
    - 0.9243
    - 1.2701
  direct/cv-kalman:
    sigma_px: 1.9186035976079123
    accel_scale: 12.37533019929097
    interval_scale: 0.885
    interval_scale_by_ttc:
    - 1.3305
    - 1.3305
    - 1.3305
    - 0.9395
  direct/inverse-kalman:
    sigma_px: 1.0
    speed_change: 0.11
    jerk: 0.33
    interval_scale: 1.7106
    interval_scale_by_ttc:
    - 1.076
    - 1.076
    - 0.8482
    - 1.0166
  direct/imm:
    sigma_px: 0.6337898357125811
    steady: 0.0210928875245274
    agile: 0.2552389943906954
    jerk: 1.3089180542186867
    hold_s: 1.7258570434728875
    regime_s: 4.462185063762018
    interval_scale: 0.8575
    interval_scale_by_ttc:
    - 4.9729
    - 4.9729
    - 1.0935
    - 1.0
  direct/arima:
    min_frames: 15
    trend_memory_s: 0.33
    interval_scale: 0.8933
    interval_scale_by_ttc:
    - 1.0
    - 1.0
    - 0.8126
    - 1.1551
  direct/sysid:
    window: 58
    min_frames: 29
    sv_factor: 4.339786830826793
    snap: 0.02534613292553018
    interval_scale: 7.8773
    interval_scale_by_ttc:
    - 0.2152
    - 0.8202
    - 1.3098
    - 0.2447
