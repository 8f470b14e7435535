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
    interval_scale: 4.9645
    interval_scale_by_ttc:
    - 0.9678
    - 1.0526
    - 0.4273
    - 1.6486
  keypoints/scalar-kalman:
    interval_scale: 2.3602
    interval_scale_by_ttc:
    - 1.4419
    - 0.8896
    - 1.0001
    - 0.6905
  keypoints/cv-kalman:
    interval_scale: 0.9668
    interval_scale_by_ttc:
    - 4.9606
    - 0.9362
    - 1.0634
    - 0.7926
  keypoints/inverse-kalman:
    interval_scale: 0.4928
    interval_scale_by_ttc:
    - 4.9467
    - 2.1116
    - 1.2898
    - 0.6492
  keypoints/inverse-kalman(motion=ca):
    interval_scale: 0.8209
    interval_scale_by_ttc:
    - 3.3405
    - 1.4144
    - 1.1879
    - 0.2472
  keypoints/inverse-kalman(adaptive=True):
    interval_scale: 0.4167
    interval_scale_by_ttc:
    - 5.8503
    - 1.7899
    - 1.439
    - 0.3693
  keypoints/imm:
    interval_scale: 0.5138
    interval_scale_by_ttc:
    - 10.8416
    - 1.6692
    - 1.3181
    - 0.472
  keypoints/arima:
    interval_scale: 0.7312
    interval_scale_by_ttc:
    - 1.8612
    - 1.3211
    - 0.8446
    - 1.0964
  keypoints/sysid:
    interval_scale: 2.3562
    interval_scale_by_ttc:
    - 3.4576
    - 0.9069
    - 0.827
    - 1.7173
  expansion/scalar-kalman:
    interval_scale: 18.1199
    interval_scale_by_ttc:
    - 0.1315
    - 0.1571
    - 0.1026
    - 1.6712
  expansion/cv-kalman:
    interval_scale: 4.7323
    interval_scale_by_ttc:
    - 0.2442
    - 0.3544
    - 0.8128
    - 1.321
  expansion/inverse-kalman:
    interval_scale: 47.936
    interval_scale_by_ttc:
    - 0.0499
    - 0.0499
    - 0.067
    - 1.0
  expansion/inverse-kalman(motion=ca):
    interval_scale: 15.6504
    interval_scale_by_ttc:
    - 0.1182
    - 0.1198
    - 0.1442
    - 0.7436
  expansion/inverse-kalman(adaptive=True):
    interval_scale: 3.9753
    interval_scale_by_ttc:
    - 0.3105
    - 0.3651
    - 0.8158
    - 1.3413
  expansion/imm:
    interval_scale: 4.1522
    interval_scale_by_ttc:
    - 0.6492
    - 0.6007
    - 0.657
    - 7.5099
  expansion/arima:
    interval_scale: 3.7369
    interval_scale_by_ttc:
    - 0.4409
    - 0.4409
    - 0.4986
    - 5.6067
  expansion/sysid:
    interval_scale: 38.7361
    interval_scale_by_ttc:
    - 0.0598
    - 0.4157
    - 0.2405
    - 1.0
  direct/scalar-kalman:
    interval_scale: 1.9204
    interval_scale_by_ttc:
    - 6.5676
    - 1.8049
    - 0.5477
    - 0.8433
  direct/cv-kalman:
    interval_scale: 2.2359
    interval_scale_by_ttc:
    - 0.9792
    - 0.9792
    - 0.803
    - 1.1587
  direct/inverse-kalman:
    interval_scale: 1.8128
    interval_scale_by_ttc:
    - 4.0178
    - 1.1631
    - 0.7286
    - 1.5038
  direct/inverse-kalman(motion=ca):
    interval_scale: 1.9089
    interval_scale_by_ttc:
    - 7.18
    - 1.3487
    - 0.5533
    - 4.0463
  direct/inverse-kalman(adaptive=True):
    interval_scale: 1.6528
    interval_scale_by_ttc:
    - 3.2194
    - 1.2214
    - 0.8162
    - 1.2416
  direct/imm:
    interval_scale: 1.7367
    interval_scale_by_ttc:
    - 3.4599
    - 1.482
    - 0.491
    - 1.0587
  direct/arima:
    interval_scale: 1.0463
    interval_scale_by_ttc:
    - 3.7673
    - 0.817
    - 0.7129
    - 1.6057
  direct/sysid:
    interval_scale: 5.9629
    interval_scale_by_ttc:
    - 10.035
    - 1.6204
    - 0.5729
    - 0.9524
