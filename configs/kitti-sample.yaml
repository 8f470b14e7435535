name: kitti-sample
sequences:
  - name: kitti-sfnd
    kitti:
      drive: ${TTCBENCH_DATA}/real/kitti_sfnd/2011_09_26/2011_09_26_drive_0000_sync
    target: {color: red}
segmenters:
  - color: {}
  - contour: {}
  - keypoints: {}
  - expansion: {}
models:
  - scalar-kalman: {}
  - cv-kalman: {}
  - inverse-kalman: {}
  - imm: {}
  - arima: {}
  - sysid: {}
metrics:
  rank_by: rte_median_range
