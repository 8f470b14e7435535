# Short, fast approaches at low frame rates: what a drone or a hand-held camera flying at a
# wall gets before it must stop. 15-40 frames at 5 and 10 fps, the camera closing at 0.8-1.5
# m/s and stopping about 1 m short; printed (textured) walls, a door, the painted end of a
# corridor (side walls, skirting boards, a ceiling with lamps), a box and a car, with
# the disturbances of a small flying camera: pitch, yaw and roll jitter, bob, a sideways sway,
# shake blur, auto-exposure steps and JPEG. A model must forecast from its first few
# measurements here: a 5 fps approach is over in 4 s.
#
# Splits: seed 1 of each scene is dev (what estimators may be tuned on), seeds 2 and 3 are
# test, and the car family is held back entirely (test): the board ranks by test.
name: short
description: short fast approaches at 5 and 10 fps (15-40 frames) at walls, a door, a corridor
  end, a box and a car, with drone shake, blur, exposure steps and JPEG
x-flying: &flying {sensor_std: 4.0, light_flicker: 0.02, pitch_deg: 1.0, yaw_deg: 1.0,
                   roll_deg: 1.0, bob_m: 0.02, sway_deg: 2.0, sway_period_s: 3.0, blur_px: 2.0,
                   exposure_step: 0.15, exposure_every_s: 1.5, jpeg_quality: 60}
x-drone: &drone
  fps: 5
  focal_px: 537
  width: 856
  height: 480
  camera_height_m: 1.2
  noise: *flying
sequences:
  - name: wall-5fps
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *drone
      frames: 20
      obstacle: {shape: wall, texture: print, distance_m: 5.0}
      motion: {speed_mps: 1.0}
    target: {color: red}
  - name: door-5fps
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *drone
      frames: 16
      obstacle: {shape: door, color: brown, width_m: 0.9, height_m: 2.0, distance_m: 5.0}
      motion: {speed_mps: 1.2, phases: [{start_s: 1.6, accel_mps2: -0.3}]}
    target: {color: red}
  - name: corridor-5fps
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *drone
      frames: 24
      # flying 0.3 m right of the centre line of a 2.2 m corridor at its painted end wall
      corridor: {width_m: 2.2, height_m: 2.6, lateral_m: -0.3}
      obstacle: {shape: wall, distance_m: 6.0}
      motion: {speed_mps: 1.0, phases: [{start_s: 2.4, accel_mps2: -0.3}]}
    target: {color: red}
  - name: wall-10fps
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *drone
      fps: 10
      frames: 40
      obstacle: {shape: wall, texture: print, color: white, distance_m: 4.5}
      motion: {speed_mps: 0.8, phases: [{start_s: 2.0, accel_mps2: -0.15}]}
    target: {color: red}
  - name: box-10fps
    seeds: [1, 2, 3]
    split: {dev: [1]}
    synthetic:
      <<: *drone
      fps: 10
      frames: 30
      camera_height_m: 0.4
      obstacle: {shape: box, color: red, width_m: 0.5, height_m: 0.6, depth_m: 0.5,
                 distance_m: 5.0}
      motion: {speed_mps: 1.5, phases: [{start_s: 1.5, accel_mps2: -0.5}]}
    target: {color: red}
  - name: car-5fps
    seeds: [1, 2, 3]
    split: test
    synthetic:
      frames: 25
      fps: 5
      focal_px: 721.5377
      width: 1242
      height: 375
      camera_height_m: 1.65
      obstacle: {shape: car, color: grey, width_m: 1.7, height_m: 1.45, depth_m: 1.5,
                 distance_m: 9.0}
      motion: {speed_mps: 1.5, phases: [{start_s: 2.0, accel_mps2: -0.25}]}
      noise: {sensor_std: 3.0, light_flicker: 0.01, pitch_deg: 0.3, blur_px: 1.5,
              exposure_step: 0.1, jpeg_quality: 70}
    target: {color: red, roi: [529, 190, 184, 140]}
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
  rank_by: rte_median
