# Public datasets `ttcbench data fetch NAME` downloads. Each file: url, sha256 (null: the
# publisher gives none; the first fetch records it in the cache's pins.json and later fetches
# must match), unpack (zip, tar or none). `path` is the folder a config reads, relative to the
# dataset's cache folder; `source` the source plugin that reads it.
#
# KITTI raw data (Geiger et al., 2013), licence CC BY-NC-SA 3.0; see
# https://www.cvlibs.net/datasets/kitti/raw_data.php. City drives of 2011-09-26 with their
# calibration; the lead vehicle's ground truth comes from the velodyne scans.
kitti-2011_09_26_drive_0001:
  description: KITTI raw city drive 2011-09-26 0001 (synced, rectified) with the day's calibration
  licence: CC BY-NC-SA 3.0 (KITTI)
  source: kitti
  path: 2011_09_26/2011_09_26_drive_0001_sync
  files:
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_calib.zip
      unpack: zip
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_drive_0001/2011_09_26_drive_0001_sync.zip
      unpack: zip
kitti-2011_09_26_drive_0005:
  description: KITTI raw city drive 2011-09-26 0005 (synced, rectified) with the day's calibration
  licence: CC BY-NC-SA 3.0 (KITTI)
  source: kitti
  path: 2011_09_26/2011_09_26_drive_0005_sync
  files:
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_calib.zip
      unpack: zip
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_drive_0005/2011_09_26_drive_0005_sync.zip
      unpack: zip
kitti-2011_09_26_drive_0009:
  description: KITTI raw city drive 2011-09-26 0009 (synced, rectified) with the day's calibration
  licence: CC BY-NC-SA 3.0 (KITTI)
  source: kitti
  path: 2011_09_26/2011_09_26_drive_0009_sync
  files:
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_calib.zip
      unpack: zip
    - url: https://s3.eu-central-1.amazonaws.com/avg-kitti/raw_data/2011_09_26_drive_0009/2011_09_26_drive_0009_sync.zip
      unpack: zip
