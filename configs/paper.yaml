# The paper's experiments, replicated: a robot approaches, at constant speed, (1) an opaque red
# cylinder and (2) a bright green sphere; 210 frames (7 s at 30 fps); noisy measurements from
# lighting changes and an uneven floor.
# Splits: the red cylinder is dev (what estimators may be tuned on), the green sphere test.
name: paper
description: >
  "Predicting Collisions in Mobile Robot Navigation by Kalman Filter" (2018), Figs. 8-9:
  colour segmentation, bounding-box height, Kalman filter, tau margin.
sequences:
  - name: red-cylinder
    split: dev
    synthetic:
      frames: 210
      fps: 30
      focal_px: 500
      camera_height_m: 0.15
      obstacle: {shape: cylinder, color: red, radius_m: 0.08, height_m: 0.30, distance_m: 2.8}
      motion: {speed_mps: 0.35}
      noise: {sensor_std: 4.0, light_flicker: 0.04, light_drift: -0.15, bob_m: 0.004, pitch_deg: 0.4}
      seed: 1
  - name: green-sphere
    split: test
    synthetic:
      frames: 210
      fps: 30
      focal_px: 500
      camera_height_m: 0.15
      obstacle: {shape: sphere, color: green, radius_m: 0.10, distance_m: 2.8}
      motion: {speed_mps: 0.35}
      noise: {sensor_std: 4.0, light_flicker: 0.04, light_drift: 0.15, bob_m: 0.004, pitch_deg: 0.4}
      seed: 2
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
output:
  # the paper's own pipeline drawn as its Figs. 8-9: measured angle, filtered over measured,
  # the noisiest window zoomed, the first 30 frames (results/paper/plots/*__filter.png)
  filter_figures:
    - {segmenter: color, model: scalar-kalman}
