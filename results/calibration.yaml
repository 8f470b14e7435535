# interval scales calibrated on the dev cells of 5 run(s) by: ttcbench calibrate results/hard results/real-camera results/short results/kitti-sample results/real --out results/calibration.yaml
format: 1
suite: hard,real-camera,short,kitti-sample,real
metric: interval_coverage
segmenters: {}
models:
  color/scalar-kalman:
    interval_scale: 0.6893
    interval_scale_by_ttc:
    - 1.8738
    - 1.2984
    - 0.8445
    - 1.309
  color/cv-kalman:
    interval_scale: 2.1046
    interval_scale_by_ttc:
    - 0.3079
    - 0.3079
    - 0.7906
    - 1.9455
  color/inverse-kalman:
    interval_scale: 1.1068
    interval_scale_by_ttc:
    - 0.4481
    - 0.5193
    - 0.5362
    - 2.4667
  color/inverse-kalman(motion=ca):
    interval_scale: 0.598
    interval_scale_by_ttc:
    - 0.5619
    - 0.8231
    - 0.876
    - 6.5909
  color/inverse-kalman(adaptive=True):
    interval_scale: 0.7501
    interval_scale_by_ttc:
    - 0.6612
    - 0.7344
    - 0.6791
    - 3.8129
  color/imm:
    interval_scale: 0.6938
    interval_scale_by_ttc:
    - 0.9957
    - 0.8764
    - 0.771
    - 3.2067
  color/arima:
    interval_scale: 0.6137
    interval_scale_by_ttc:
    - 0.6182
    - 0.8015
    - 0.8483
    - 2.1911
  color/sysid:
    interval_scale: 4.7639
    interval_scale_by_ttc:
    - 1.0061
    - 1.0903
    - 0.4907
    - 1.5305
  contour/scalar-kalman:
    interval_scale: 3.2591
    interval_scale_by_ttc:
    - 1.382
    - 0.4178
    - 0.3163
    - 1.2311
  contour/cv-kalman:
    interval_scale: 2.3972
    interval_scale_by_ttc:
    - 1.3982
    - 0.3474
    - 0.6493
    - 1.956
  contour/inverse-kalman:
    interval_scale: 1.7986
    interval_scale_by_ttc:
    - 0.4945
    - 0.4497
    - 0.5803
    - 8.0707
  contour/inverse-kalman(motion=ca):
    interval_scale: 1.1191
    interval_scale_by_ttc:
    - 2.2758
    - 0.6727
    - 0.8412
    - 5.7996
  contour/inverse-kalman(adaptive=True):
    interval_scale: 1.2936
    interval_scale_by_ttc:
    - 0.3251
    - 0.516
    - 0.7162
    - 3.9583
  contour/imm:
    interval_scale: 1.0676
    interval_scale_by_ttc:
    - 2.5437
    - 0.6384
    - 0.6791
    - 1.8871
  contour/arima:
    interval_scale: 1.0104
    interval_scale_by_ttc:
    - 0.9892
    - 0.5729
    - 0.5687
    - 2.462
  contour/sysid:
    interval_scale: 5.2991
    interval_scale_by_ttc:
    - 1.1525
    - 1.0065
    - 0.4004
    - 1.5445
  keypoints/scalar-kalman:
    interval_scale: 23.0802
    interval_scale_by_ttc:
    - 0.1012
    - 0.0669
    - 0.0506
    - 1.0
  keypoints/cv-kalman:
    interval_scale: 145.7303
    interval_scale_by_ttc:
    - 0.0055
    - 0.0055
    - 0.0071
    - 1.0
  keypoints/inverse-kalman:
    interval_scale: 46.0226
    interval_scale_by_ttc:
    - 0.0535
    - 0.0206
    - 0.014
    - 1.0
  keypoints/inverse-kalman(motion=ca):
    interval_scale: 12.9412
    interval_scale_by_ttc:
    - 0.0897
    - 0.0897
    - 0.0542
    - 1.1238
  keypoints/inverse-kalman(adaptive=True):
    interval_scale: 46.0226
    interval_scale_by_ttc:
    - 0.0535
    - 0.0206
    - 0.0133
    - 1.0
  keypoints/imm:
    interval_scale: 66.4104
    interval_scale_by_ttc:
    - 0.0131
    - 0.0131
    - 0.0106
    - 1.0
  keypoints/arima:
    interval_scale: 83.6227
    interval_scale_by_ttc:
    - 0.0189
    - 0.0087
    - 0.0084
    - 1.0
  keypoints/sysid:
    interval_scale: 99.0409
    interval_scale_by_ttc:
    - 0.0941
    - 0.0245
    - 0.021
    - 1.9988
  expansion/scalar-kalman:
    interval_scale: 30.2825
    interval_scale_by_ttc:
    - 0.0787
    - 0.094
    - 0.0654
    - 1.0
  expansion/cv-kalman:
    interval_scale: 5.7006
    interval_scale_by_ttc:
    - 0.2042
    - 0.2942
    - 0.6747
    - 1.7067
  expansion/inverse-kalman:
    interval_scale: 63.414
    interval_scale_by_ttc:
    - 0.0377
    - 0.0377
    - 0.0506
    - 1.0
  expansion/inverse-kalman(motion=ca):
    interval_scale: 15.6504
    interval_scale_by_ttc:
    - 0.147
    - 0.1198
    - 0.1434
    - 0.8571
  expansion/inverse-kalman(adaptive=True):
    interval_scale: 4.0789
    interval_scale_by_ttc:
    - 0.3026
    - 0.3559
    - 0.795
    - 1.3052
  expansion/imm:
    interval_scale: 4.9168
    interval_scale_by_ttc:
    - 0.5483
    - 0.5073
    - 0.5505
    - 13.5067
  expansion/arima:
    interval_scale: 4.3541
    interval_scale_by_ttc:
    - 0.3784
    - 0.3784
    - 0.4279
    - 7.0454
  expansion/sysid:
    interval_scale: 139.6214
    interval_scale_by_ttc:
    - 0.0166
    - 0.1153
    - 0.0667
    - 1.0
  direct/scalar-kalman:
    interval_scale: 1.9279
    interval_scale_by_ttc:
    - 6.5421
    - 1.7977
    - 0.5379
    - 0.7947
  direct/cv-kalman:
    interval_scale: 2.2411
    interval_scale_by_ttc:
    - 0.977
    - 0.977
    - 0.8109
    - 1.1549
  direct/inverse-kalman:
    interval_scale: 1.8128
    interval_scale_by_ttc:
    - 4.0178
    - 1.1701
    - 0.7256
    - 1.5276
  direct/inverse-kalman(motion=ca):
    interval_scale: 1.9088
    interval_scale_by_ttc:
    - 7.1803
    - 1.3488
    - 0.5568
    - 2.5869
  direct/inverse-kalman(adaptive=True):
    interval_scale: 1.6528
    interval_scale_by_ttc:
    - 3.2194
    - 1.2214
    - 0.8162
    - 1.2416
  direct/imm:
    interval_scale: 1.756
    interval_scale_by_ttc:
    - 3.4219
    - 1.4658
    - 0.4839
    - 1.0471
  direct/arima:
    interval_scale: 1.0492
    interval_scale_by_ttc:
    - 3.7567
    - 0.8215
    - 0.7108
    - 1.6012
  direct/sysid:
    interval_scale: 5.9494
    interval_scale_by_ttc:
    - 10.0578
    - 1.624
    - 0.5742
    - 0.9654
