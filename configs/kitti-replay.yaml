# The KITTI sample drive's motion, rendered: the lead car's closing speed from the lidar
# (../shared/data/real/kitti_sfnd) replayed as a synthetic scene with exact ground truth, so
# that the size models are judged on a real speed profile without a segmenter's errors. The
# profile is derived from the drive (CC BY-NC-SA 3.0) and so lives in the data cache, never in
# the repository; `make demo` writes it first with
#   python -m ttcbench_recorded.profile <drive> ${TTCBENCH_DATA_CACHE}/profiles/kitti-sfnd.csv
# which also prints the first distance (7.7 m). The camera is KITTI's (f = 721.5 px, 10 Hz,
# 1242x375, 1.65 m above the road); the obstacle a red car's rear 1.7 m wide, 1.45 m tall,
# measured by its lamps (color) and by the scale of the whole rear (expansion, direct).
# Splits: seed 1 is dev, seeds 2 and 3 test.
name: kitti-replay
description: the KITTI sample drive's closing speed replayed on a rendered car
sequences:
  - name: kitti-replay
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      frames: 77
      fps: 10
      focal_px: 721.5377
      width: 1242
      height: 375
      camera_height_m: 1.65
      obstacle: {shape: car, color: red, width_m: 1.7, height_m: 1.45, depth_m: 1.0,
                 distance_m: 7.7, texture: print}
      motion: {profile: "${TTCBENCH_DATA_CACHE}/profiles/kitti-sfnd.csv"}
      noise: {sensor_std: 3.0, light_flicker: 0.02, bob_m: 0.002, pitch_deg: 0.2}
segmenters:
  - color: {}
  - expansion: {}
  - direct: {}
models:
  - scalar-kalman: {}
  - cv-kalman: {}
  - inverse-kalman: {}
  - inverse-kalman: {motion: ca}
  - inverse-kalman: {adaptive: true}
  - imm: {}
  - arima: {}
  - sysid: {}
metrics:
  rank_by: rte_median_range
