# The real KITTI drive of kitti-sample.yaml seen by slower cameras: all of its 78 frames
# (10 Hz), every 2nd (5 Hz, 39 frames) and every 3rd (3.3 Hz, 26 frames). `every: N` keeps
# every N-th frame of the source and restates the lidar ground truth on the kept frames (a
# TTC of tau frames at 10 Hz is tau / N frames), so the blur and exposure stay those of the
# 10 Hz camera and only the frame rate changes: how the estimators' defaults hold when the
# camera is slower than the one they were chosen on.
# Split: dev (the same drive the defaults were chosen looking at).
name: kitti-rates
description: the real KITTI drive at 10, 5 and 3.3 Hz (every 1st, 2nd, 3rd frame)
x-drive: &drive
  drive: ${TTCBENCH_DATA}/real/kitti_sfnd/2011_09_26/2011_09_26_drive_0000_sync
sequences:
  - {name: kitti-10hz, split: dev, kitti: *drive, target: {color: red}}
  - {name: kitti-5hz, split: dev, every: 2, kitti: *drive, target: {color: red}}
  - {name: kitti-3hz, split: dev, every: 3, kitti: *drive, target: {color: red}}
segmenters:
  - color: {}
  - contour: {}
  - keypoints: {}
  - expansion: {}
  - direct: {}
models:
  - scalar-kalman: {}
  - cv-kalman: {}
  - inverse-kalman: {}
  - imm: {}
  - arima: {}
  - sysid: {}
metrics:
  # as kitti-sample: past 14 s the TTC is a near stop's
  rank_by: rte_median_range
