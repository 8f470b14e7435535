# A real KITTI raw drive (../shared/data/real/kitti_sfnd, or $TTCBENCH_DATA; CC BY-NC-SA 3.0,
# read where it lies, never copied): 78 frames at 10 Hz, 1242x375, the ego car following a grey
# car through city traffic, braking and stopping about 4.1 m behind it; red distractors (a
# panel truck in the next lane, other cars' lamps, a traffic light). `make demo` runs it when
# the data is there.
#
# Ground truth from the lidar (the kitti source): distance to the lead car's nearest surface
# (5th percentile of the ego-lane points' depth), TTC from a Savitzky-Golay closing speed; the
# car itself is the lidar cluster at that surface, whose projection is the true image box per
# frame (segmenters.csv scores each segmenter's size against its width or height and its box
# by IoU) and, in frame 0, the target ROI. The only other thing the sequence says: its colour
# cue is red (the tail lamps).
# Split: dev. Defaults were chosen looking at this drive, so it is development data: the
# board says it has no test data (configs/kitti.yaml's two drives are test).
name: kitti-sample
description: a real KITTI drive behind a braking car, lidar ground truth of distance and box
sequences:
  - name: kitti-sfnd
    split: dev
    kitti:
      drive: ${TTCBENCH_DATA}/real/kitti_sfnd/2011_09_26/2011_09_26_drive_0000_sync
    target: {color: red}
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
policies:
  - threshold: {}
  - hysteresis: {}
  - probabilistic: {}
  - stop-aware: {}
metrics:
  # a car ahead in city traffic is 5-13 s away here; past 14 s the TTC is a near stop's
  rank_by: rte_median_range
