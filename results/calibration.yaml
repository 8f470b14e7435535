# interval scales calibrated on the dev cells of 5 run(s) by: ttcbench calibrate results/hard results/real-camera results/short results/kitti-sample results/real --out results/calibration.yaml
format: 1
suite: hard,real-camera,short,kitti-sample,real
metric: interval_coverage
segmenters: {}
models:
  color/scalar-kalman:
    interval_scale: 0.7223
  color/cv-kalman:
    interval_scale: 2.1662
  color/inverse-kalman:
    interval_scale: 1.1098
  color/inverse-kalman(motion=ca):
    interval_scale: 0.5974
  color/inverse-kalman(adaptive=True):
    interval_scale: 0.746
  color/imm:
    interval_scale: 0.6984
  color/arima:
    interval_scale: 0.6178
  color/sysid:
    interval_scale: 4.7639
  contour/scalar-kalman:
    interval_scale: 3.2591
  contour/cv-kalman:
    interval_scale: 2.599
  contour/inverse-kalman:
    interval_scale: 1.7597
  contour/inverse-kalman(motion=ca):
    interval_scale: 1.1191
  contour/inverse-kalman(adaptive=True):
    interval_scale: 1.2853
  contour/imm:
    interval_scale: 1.0382
  contour/arima:
    interval_scale: 1.0157
  contour/sysid:
    interval_scale: 5.3338
  keypoints/scalar-kalman:
    interval_scale: 18.1893
  keypoints/cv-kalman:
    interval_scale: 59.649
  keypoints/inverse-kalman:
    interval_scale: 27.1822
  keypoints/inverse-kalman(motion=ca):
    interval_scale: 21.6083
  keypoints/inverse-kalman(adaptive=True):
    interval_scale: 8.5506
  keypoints/imm:
    interval_scale: 30.2925
  keypoints/arima:
    interval_scale: 13.3036
  keypoints/sysid:
    interval_scale: 165.8343
  expansion/scalar-kalman:
    interval_scale: 18.1199
  expansion/cv-kalman:
    interval_scale: 5.5676
  expansion/inverse-kalman:
    interval_scale: 35.7264
  expansion/inverse-kalman(motion=ca):
    interval_scale: 15.6504
  expansion/inverse-kalman(adaptive=True):
    interval_scale: 4.0789
  expansion/imm:
    interval_scale: 4.9642
  expansion/arima:
    interval_scale: 5.3594
  expansion/sysid:
    interval_scale: 139.6214
  direct/scalar-kalman:
    interval_scale: 1.8869
  direct/cv-kalman:
    interval_scale: 2.2402
  direct/inverse-kalman:
    interval_scale: 1.8235
  direct/inverse-kalman(motion=ca):
    interval_scale: 1.8541
  direct/inverse-kalman(adaptive=True):
    interval_scale: 1.6736
  direct/imm:
    interval_scale: 1.7367
  direct/arima:
    interval_scale: 1.0694
  direct/sysid:
    interval_scale: 6.1538
