# The real spray-can sequence (../shared/data/real/byu_can, or $TTCBENCH_DATA): 18 grey frames
# of a camera translated 15.25 mm per frame toward a dark can in front of a light wall. No
# timestamps: the time unit is the frame (fps: 30 is only a label for the seconds columns).
# Ground truth: the TTC to the can's axis plane per frame (gt.csv) and the contact with that
# plane at 0-based frame 43.4 (the front surface is reached at 41.2).
# Split: dev. The can was looked at when defaults were chosen, so it is development data:
# the board says it has no test data.
name: real
sequences:
  - name: byu-can
    split: dev
    folder:
      path: ${TTCBENCH_DATA}/real/byu_can/images
      pattern: "T*.jpg"
      fps: 30
      focal_px: 825.09
      ground_truth: ${TTCBENCH_DATA}/real/byu_can/gt.csv
      collision_frame: 43.4
segmenters:
  - contour: {dimension: width}
  - keypoints: {dimension: width}
  - expansion: {dimension: width}
  - direct: {dimension: width}
models:
  - scalar-kalman: {}
  - cv-kalman: {}
  - inverse-kalman: {}
  - inverse-kalman: {motion: ca}
  - inverse-kalman: {adaptive: true}
  - imm: {}
  - arima: {min_frames: 8}
  - sysid: {min_frames: 8}
policies:
  - threshold: {}
  - hysteresis: {}
  - probabilistic: {}
  - stop-aware: {}
metrics:
  warmup_frames: 5
  # the question on this sequence is when the camera reaches the can: rank by the error of the
  # forecast contact frame (all 18 frames are within 2 s of it)
  rank_by: cf_err_median_2s
