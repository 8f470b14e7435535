# Rendered scenes with what real cameras do to images, so that what works on the one real
# drive is tested on more than one recording: JPEG compression, shake blur, auto-exposure
# steps, camera jitter, frame rates of 5 and 15 fps, low-texture painted walls and a door.
# Ground truth is exact (distance to the nearest surface). Every disturbance is drawn from the
# scene's seed, so the frames are the same on every machine.
#
# Drives: KITTI's camera (f = 721.5 px, 1242x375, 1.65 m above the road) 8 m behind a grey car
# with red lamps (1.7 m wide, 1.45 m tall) that speeds up and brakes to a stop 4 m short;
# target.roi is the car's box in the first frame, as a lidar gives it.
# Corridors: a drone's camera (f = 537 px, 856x480, 1.2 m up, 5 fps, JPEG) flying at 0.5-1
# m/s toward a painted wall or a door and stopping about 1 m short: no outline but the door's.
#
# Splits: seed 1 of each scene is dev, seed 2 test; the 15 Hz drive and the slow corridor
# flight are held back entirely (test). The board ranks by test.
name: real-camera
description: rendered drives and corridor flights with JPEG, blur, exposure steps, jitter and
  low frame rates
x-drive: &drive
  frames: 80
  fps: 10
  focal_px: 721.5377
  width: 1242
  height: 375
  camera_height_m: 1.65
  obstacle: {shape: car, color: grey, width_m: 1.7, height_m: 1.45, depth_m: 1.5,
             distance_m: 8.0}
  # 0.7 m/s, speeding up to 1.0 m/s, then braking at 0.35 m/s^2 to a stop ~4 m short
  motion: {speed_mps: 0.7, phases: [{start_s: 1.0, accel_mps2: 0.3},
                                    {start_s: 2.0, accel_mps2: 0.0},
                                    {start_s: 3.0, accel_mps2: -0.35}]}
  noise: &camera {sensor_std: 3.0, light_flicker: 0.01, pitch_deg: 0.2, blur_px: 1.5,
                  exposure_step: 0.1, jpeg_quality: 75}
x-corridor: &corridor
  frames: 40
  fps: 5
  focal_px: 537
  width: 856
  height: 480
  camera_height_m: 1.2
  obstacle: {shape: wall, distance_m: 6.0}
  # 0.9 m/s, braking at 0.1 m/s^2 from 2 s: about 1 m short at the end
  motion: {speed_mps: 0.9, phases: [{start_s: 2.0, accel_mps2: -0.1}]}
  noise: &flying {sensor_std: 4.0, light_flicker: 0.02, pitch_deg: 1.0, yaw_deg: 1.0,
                  bob_m: 0.02, blur_px: 2.5, exposure_step: 0.15, jpeg_quality: 60}
sequences:
  - name: drive-10hz
    seeds: [1, 2]
    split: {dev: [1]}
    synthetic: {<<: *drive}
    target: {color: red, roi: [544, 205, 153, 131]}
  - name: drive-5hz
    seeds: [1, 2]
    split: {dev: [1]}
    synthetic: {<<: *drive, frames: 40, fps: 5}
    target: {color: red, roi: [544, 205, 153, 131]}
  - name: drive-15hz
    seeds: [1, 2]
    split: test
    synthetic: {<<: *drive, frames: 120, fps: 15}
    target: {color: red, roi: [544, 205, 153, 131]}
  - name: corridor-wall
    seeds: [1, 2]
    split: {dev: [1]}
    synthetic: {<<: *corridor}
    target: {color: red}
  - name: corridor-door
    seeds: [1, 2]
    split: {dev: [1]}
    synthetic:
      <<: *corridor
      obstacle: {shape: door, color: brown, width_m: 0.9, height_m: 2.0, distance_m: 6.0}
    target: {color: red}
  - name: corridor-slow
    seeds: [1, 2]
    split: test
    synthetic:
      <<: *corridor
      motion: {speed_mps: 0.5, phases: [{start_s: 4.0, accel_mps2: -0.05}]}
      obstacle: {shape: wall, distance_m: 5.0}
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
metrics:
  rank_by: rte_median_range
