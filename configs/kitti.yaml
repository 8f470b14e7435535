# KITTI raw city drives (CC BY-NC-SA 3.0), fetched once with
#   ttcbench data fetch kitti-2011_09_26_drive_0001 kitti-2011_09_26_drive_0005
# into the dataset cache ($TTCBENCH_DATA_CACHE, default ~/.cache/ttcbench/data). `make demo`
# runs this config only when both are there.
#
# Camera 2 (colour, left), focal length from P_rect_02, 10 Hz from the timestamps (gaps are
# missing frames). Ground truth: the lead obstacle in the ego lane (velodyne box: 2-20 m ahead,
# +-2 m lateral, 0.2-0.8 m above the road), its nearest surface as the 5th percentile of the
# points' forward distance in the camera frame; speed by a Savitzky-Golay derivative (1 s,
# degree 2); TTC where the closing speed exceeds 0.1 m/s. The ROI is the lead obstacle's box in
# its first measured frame. No colour is known, so the colour segmenter is not run.
name: kitti
description: KITTI raw city drives, lead-vehicle ground truth from the velodyne
sequences:
  - name: kitti-0001
    kitti:
      drive: ${TTCBENCH_DATA_CACHE}/kitti-2011_09_26_drive_0001/2011_09_26/2011_09_26_drive_0001_sync
  - name: kitti-0005
    kitti:
      drive: ${TTCBENCH_DATA_CACHE}/kitti-2011_09_26_drive_0005/2011_09_26/2011_09_26_drive_0005_sync
segmenters:
  - contour: {}
  - keypoints: {}
  - expansion: {}
models:
  - scalar-kalman: {}
  - cv-kalman: {}
  - inverse-kalman: {}
  - inverse-kalman: {motion: ca}
  - inverse-kalman: {adaptive: true}
  - imm: {}
  - arima: {}
  - sysid: {}
policies:
  - threshold: {}
  - hysteresis: {}
  - probabilistic: {}
  - stop-aware: {}
metrics:
  # a car ahead in city traffic is mostly 3-15 s away: rank over all frames with a true TTC
  rank_by: rte_median
