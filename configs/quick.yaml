# The quick start: one short rendered approach (4 s at 30 fps, a red cylinder from 2.2 m at
# 0.4 m/s, with sensor noise, flicker and a bobbing camera), two segmenters, three models.
# Two seeds (one dev, one test), about 15 seconds on two cores: `ttcbench run quick`.
name: quick
description: >
  The quick start: one short rendered approach, two segmenters (the paper's colour box, the
  photometric alignment of the box), three size models (the paper's scalar Kalman filter,
  the inverse-size filter, the interacting multiple model).
sequences:
  - name: red-cylinder
    # seed 1 is dev (what `ttcbench tune quick` chooses parameters on), seed 2 test
    seeds: [1, 2]
    split: {dev: [1]}
    synthetic:
      frames: 120
      fps: 30
      focal_px: 500
      camera_height_m: 0.15
      obstacle: {shape: cylinder, color: red, radius_m: 0.08, height_m: 0.30, distance_m: 2.2}
      motion: {speed_mps: 0.4}
      noise: {sensor_std: 4.0, light_flicker: 0.04, light_drift: -0.15, bob_m: 0.004, pitch_deg: 0.4}
segmenters:
  - color: {}
  - direct: {}
models:
  - scalar-kalman: {}
  - inverse-kalman: {}
  - imm: {}
policies:
  - threshold: {}
