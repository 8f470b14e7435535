# interval scales calibrated on the dev cells of 5 run(s) by: ttcbench calibrate results/hard results/real-camera results/short results/kitti-sample results/real --out results/calibration.yaml
format: 1
suite: hard,real-camera,short,kitti-sample,real
metric: interval_coverage
segmenters: {}
models:
  color/scalar-kalman:
    interval_scale: 1.0055
  color/cv-kalman:
    interval_scale: 2.1662
  color/inverse-kalman:
    interval_scale: 1.2991
  color/inverse-kalman(motion=ca):
    interval_scale: 0.598
  color/inverse-kalman(adaptive=True):
    interval_scale: 0.7303
  color/imm:
    interval_scale: 0.6984
  color/arima:
    interval_scale: 0.631
  color/sysid:
    interval_scale: 4.7639
  contour/scalar-kalman:
    interval_scale: 6.1404
  contour/cv-kalman:
    interval_scale: 2.599
  contour/inverse-kalman:
    interval_scale: 2.0462
  contour/inverse-kalman(motion=ca):
    interval_scale: 1.1174
  contour/inverse-kalman(adaptive=True):
    interval_scale: 1.2814
  contour/imm:
    interval_scale: 1.0382
  contour/arima:
    interval_scale: 1.0576
  contour/sysid:
    interval_scale: 5.377
  keypoints/scalar-kalman:
    interval_scale: 14.624
  keypoints/cv-kalman:
    interval_scale: 59.649
  keypoints/inverse-kalman:
    interval_scale: 42.536
  keypoints/inverse-kalman(motion=ca):
    interval_scale: 21.3665
  keypoints/inverse-kalman(adaptive=True):
    interval_scale: 8.3926
  keypoints/imm:
    interval_scale: 30.2925
  keypoints/arima:
    interval_scale: 13.3036
  keypoints/sysid:
    interval_scale: 165.8343
  expansion/scalar-kalman:
    interval_scale: 59.7013
  expansion/cv-kalman:
    interval_scale: 5.6196
  expansion/inverse-kalman:
    interval_scale: 44.5661
  expansion/inverse-kalman(motion=ca):
    interval_scale: 15.676
  expansion/inverse-kalman(adaptive=True):
    interval_scale: 4.0863
  expansion/imm:
    interval_scale: 4.9642
  expansion/arima:
    interval_scale: 23.3861
  expansion/sysid:
    interval_scale: 139.6214
  direct/scalar-kalman:
    interval_scale: 2.4861
  direct/cv-kalman:
    interval_scale: 2.2402
  direct/inverse-kalman:
    interval_scale: 2.0823
  direct/inverse-kalman(motion=ca):
    interval_scale: 1.8568
  direct/inverse-kalman(adaptive=True):
    interval_scale: 1.6653
  direct/imm:
    interval_scale: 1.7367
  direct/arima:
    interval_scale: 1.1096
  direct/sysid:
    interval_scale: 6.1538
