# Hard cases for a robot that must stop in time. Every scene is the paper's setup (640x480,
# f = 500 px, 30 fps, camera 0.15 m above the floor, red cylinder of radius 0.08 m and height
# 0.30 m) with moderate noise, 150 frames (5 s), three seeds each; ground truth is exact under
# the stated motion (distance to the nearest surface, TTC = distance / closing speed, the true
# contact frame or none).
# Splits: seed 1 of each scenario is dev (what estimators may be tuned on), seeds 2 and 3
# are test; four families are held back entirely (test): distractor-passes, stop-and-go-near,
# swing and odometry. The board ranks by test.
name: hard
description: braking, accelerating, stopping, receding, static, flicker, bob, occlusion and
  dropouts, growth out of the image, a distractor, an obstacle beside the path; for the
  measurement methods, a printed box, a car's rear, a sideways drift, a wall with no outline
  and a distractor the robot passes.

x-scene: &scene
  frames: 150
  fps: 30
  focal_px: 500
  camera_height_m: 0.15
  obstacle: &cylinder {shape: cylinder, color: red, radius_m: 0.08, height_m: 0.30, distance_m: 2.5}
  noise: &noise {sensor_std: 3.0, light_flicker: 0.02, bob_m: 0.002, pitch_deg: 0.2}

sequences:
  # 0.5 m/s, braking at 0.05 m/s^2 from 1.5 s: still closing (0.33 m/s) at the end, contact
  # at about frame 180
  - name: braking
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.5, phases: [{start_s: 1.5, accel_mps2: -0.05}]}
  # 0.2 m/s, accelerating at 0.08 m/s^2 from 1 s, from 2.0 m: contact about 0.6 s after the end
  - name: accelerating
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, distance_m: 2.0}
      motion: {speed_mps: 0.2, phases: [{start_s: 1.0, accel_mps2: 0.08}]}
  # 0.5 m/s, braking at 0.25 m/s^2 from 2 s: stops at 4 s, 0.5 m short (no contact)
  - name: stop-short
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, distance_m: 2.0}
      motion: {speed_mps: 0.5, phases: [{start_s: 2.0, accel_mps2: -0.25}]}
  # the obstacle recedes at 0.3 m/s from 1.0 m (no contact)
  - name: receding
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, distance_m: 1.0}
      motion: {speed_mps: -0.3}
  # the robot stands still 1.5 m away (no contact)
  - name: static
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, distance_m: 1.5}
      motion: {speed_mps: 0.0}
  # 0.4 m/s with strong light flicker (15 % per frame) and a 30 % darkening over the run
  - name: flicker
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      noise: {<<: *noise, light_flicker: 0.15, light_drift: -0.3}
  # 0.4 m/s over an uneven floor: camera height jitter 1 cm, pitch jitter 1.5 degrees
  - name: bob
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      noise: {<<: *noise, bob_m: 0.01, pitch_deg: 1.5}
  # 0.4 m/s; a passer-by crosses the view from 2.0 to 3.2 s (partial, then full occlusion)
  # and 5 % of the frames are lost
  - name: occlusion
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      noise: {<<: *noise, drop_rate: 0.05}
      occluder: {start_s: 2.0, duration_s: 1.2, width_frac: 0.25, grey: 70}
  # a 0.6 m tall cylinder from 1.6 m at 0.3 m/s: it fills the image height after 3.2 s and is
  # cut by the border from then on; contact at about frame 160
  - name: out-of-frame
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, height_m: 0.6, distance_m: 1.6}
      motion: {speed_mps: 0.3}
  # 0.4 m/s with a red box of similar size 0.5 m beside the path, nearer than the obstacle
  - name: distractor
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      distractor: {shape: box, color: red, width_m: 0.16, height_m: 0.3, depth_m: 0.16,
                   distance_m: 1.4, lateral_m: 0.5, shade: 0.9}
  # 0.4 m/s toward an obstacle 0.5 m to the side: it grows, but the robot passes it
  - name: beside-path
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, lateral_m: 0.5}
      motion: {speed_mps: 0.4}
  # --- scenes for the measurement methods (each segmenter with its defaults) ---
  # 0.4 m/s toward a yellow box printed with dark blobs, from 2.5 m: colour sees holes,
  # keypoints and flow see texture
  - name: printed-box
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {shape: box, color: yellow, texture: print, width_m: 0.3, height_m: 0.3,
                 depth_m: 0.3, distance_m: 2.5}
      motion: {speed_mps: 0.4}
  # 0.4 m/s toward a car's rear: a grey body (0.6 x 0.45 m) with two red tail lamps, from 3 m;
  # the target colour is the lamps'
  - name: car-rear
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {shape: car, width_m: 0.6, height_m: 0.45, depth_m: 0.5, distance_m: 3.0,
                 texture: print}
      motion: {speed_mps: 0.4}
  # 0.4 m/s while the camera sweeps +-8 degrees of yaw every 3 s: the obstacle drifts sideways
  # across a third of the image
  - name: drift
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      noise: {<<: *noise, sway_deg: 8.0, sway_period_s: 3.0}
  # 0.4 m/s toward a printed wall 2.5 m ahead and nothing else: no outline to segment (the
  # colour segmenter is told red and finds nothing)
  - name: wall
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      obstacle: {shape: wall, distance_m: 2.5, texture: print}
      motion: {speed_mps: 0.4}
    target: {color: red}
  # 0.4 m/s; a red passer-by, the obstacle's own colour, crosses in front of it from 1.5 to
  # 2.5 s (a full-height band a fifth of the image wide): the track must not follow it
  - name: distractor-passes
    seeds: [1, 2, 3]
    split: test
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4}
      occluder: {start_s: 1.5, duration_s: 1.0, width_frac: 0.2, color: red}
  # --- speed profiles of real platforms (for the adaptive models) ---
  # 0.4 m/s swinging +-30 % with a period of 3 s (a platform that keeps changing speed)
  - name: swing
    seeds: [1, 2, 3]
    split: test
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4, swing: 0.3, swing_period_s: 3.0}
  # stop and go: 0.4 m/s, brakes at 0.8 m/s^2 from 1 s (stands still from 1.5 s), drives off
  # at 0.5 m/s^2 from 2 s up to 0.4 m/s
  - name: stop-and-go
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *scene
      motion: {speed_mps: 0.4, phases: [{start_s: 1.0, accel_mps2: -0.8},
                                        {start_s: 2.0, accel_mps2: 0.5},
                                        {start_s: 2.8, accel_mps2: 0.0}]}
  # the same stop and go 0.7 m nearer (from 1.8 m): the robot drives off again 1.1 m short,
  # so the 1-3 s before contact hold the recovery from the speed change (stop-and-go scores
  # only its last 0.6 s, 1.6 s after it)
  - name: stop-and-go-near
    seeds: [1, 2, 3]
    split: test
    synthetic:
      <<: *scene
      obstacle: {<<: *cylinder, distance_m: 1.8}
      motion: {speed_mps: 0.4, phases: [{start_s: 1.0, accel_mps2: -0.8},
                                        {start_s: 2.0, accel_mps2: 0.5},
                                        {start_s: 2.8, accel_mps2: 0.0}]}
  # a replayed speed profile (configs/profiles/odometry-example.csv, time_s, speed_mps): 0.5
  # m/s slowing to 0.3 around 2 s, then up to 0.6 m/s
  - name: odometry
    seeds: [1, 2, 3]
    split: test
    synthetic:
      <<: *scene
      motion: {profile: profiles/odometry-example.csv}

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
  plots: summary   # 60 sequences: the summary charts only (`ttcbench report DIR --plots all` for all)
