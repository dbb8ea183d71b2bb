# The companion service (`companion run --config configs/companion.yaml`). Every key is optional and
# checked; unknown keys are rejected. Install path on a board: /etc/below-horizon-saa/companion.yaml.
camera:
  source: /dev/video0        # V4L2 index or device, video file, rtsp:// URL, image folder/glob, or a GStreamer
                             # pipeline (needs an OpenCV built with GStreamer, e.g. the system OpenCV on Jetson).
                             # Prefer raw frames or the camera's main stream: at 1 Mbit/s H.264 the suite's
                             # zero-false-alarm windows lengthen (docs/simulator.md, compressed frames)
  width_px: 1280
  height_px: 960
  fps: 15
  focal_px: 3200             # 12 mm lens on 3.75 um pixels
  mount_yaw_deg: 0           # camera relative to the airframe (ZYX), pitch negative = looking down
  mount_pitch_deg: -3
  mount_roll_deg: 0
  gimbal: none               # none: fixed to the airframe. level: a gimbal holds it level and turns it with the
                             # heading (the mount is then relative to the level heading). mavlink: the gimbal's
                             # GIMBAL_DEVICE_ATTITUDE_STATUS gives the camera's attitude (any gimbal that sends
                             # it: one that smooths or locks the yaw, or that an operator points); the mount
                             # is then relative to the gimbal's frame. Body-frame bearings still go out in the
                             # airframe's body
  latency_ms: 0              # exposure to the frame's stamp: attitude is looked up this much earlier
  latency_auto: true         # measured in flight from the image motion against the attitude, used once
                             # trusted (status: camera_latency; an RTSP stream is often 100-300 ms)
detector:
  weights: null              # null: the weights shipped in the package; segnet16-jpeg.pt (a bare name: shipped),
                             # trained on JPEG crops too, for a camera that compresses (docs/simulator.md);
                             # segnet16-hardneg.pt, fewer false tracks on fixed clutter from a hovering or
                             # mast camera, but fewer aircraft confirmed (docs/results.md, real clutter)
  backend: auto              # auto: OpenVINO on CPUs where it is installed (pip extra "openvino"), else torch
  threshold: 0.999
  hold_threshold: null       # hysteresis, off: at 0.9 candidates under 0.999 may continue a track (never start
                             # one); on the suite 17 of 18 aircraft instead of 15, but weak ground clutter
                             # carries tracks too: false reports and false alarms (docs/results-hold.md)
  precision: auto            # bf16 where the CPU has it, else fp32; int8: the INT8 network (docs/int8.md)
  ignore_regions: []         # fixed parts of the view, [x, y, width, height] px: a wheel, a wing or propeller
                             # edge, burnt-in overlay text. No candidates there and no image-motion corners:
                             # e.g. [[0, 900, 1280, 60]] for an OSD line along the bottom (at most half the frame)
  keyframe_every: 6          # one of 6 horizontal bands per processed frame in turn, plus windows around the
  keyframe_scan: bands       # last candidates: every frame costs about the same (docs/performance.md, end to
                             # end; docs/results.md and docs/results-bands.md: segnet-b6 ranges). whole: the
                             # whole frame every k-th frame, windows between
  keyframe_max_gap_s: 0.3    # a frame more than 0.3 s after the last processed one runs whole (a loaded CPU:
                             # the target may have moved out of its window), unless that one was whole
  keyframe_pace: [8, 12]     # band frames slower than 85% of the camera's interval step the count up to 8,
                             # then 12 (back down when 6 fits again): a slower or throttled CPU keeps the
                             # camera's rate; on the suite b8 and b12 keep b6's range (docs/results-service.md)
tracker:
  rule: consecutive          # the paper's W-in-a-row; m_of_n for intermittent targets
  window: 31
  window_s: 2.0              # also confirm after 2 s of consecutive hits when frames are dropped
  region_px: 10
  region_px_per_s: 150       # the region grows by 10 px per 1/15 s since the last hit when frames are dropped
  coast_frames: 5            # a confirmed track survives 5 processed frames without a hit (the paper's 0 ends
                             # it at the first miss: announced again under a new id a window later); on the
                             # suite, 0.968 of the frames after a first detection report it instead of 0.905,
                             # 3 re-announcements instead of 10, no false report (docs/results-service.md)
  fragments_start_no_track: true  # a second blob in the region of a track continued in that frame is part
                             # of the same object (a near aircraft seen as two blobs), not a new track
  merge_px: 8                # blobs within 8 px of each other are one object (a near aircraft comes as
                             # several, and the nearest one's centroid jumps): one centroid, its whole size
  region_covers_object: true # the region is at least the object's size (a near aircraft spans tens of px)
  max_rate_px_s: 600         # a track also follows its own motion up to 600 px/s (40 px per frame): an
                             # aircraft crossing the view moves more than the region per frame. With the
                             # two above: all 6 aircraft of the crossing suite found instead of 3 (its 3
                             # crossers), 15 of the paper suite's 18 instead of 14, no false track
                             # (docs/results-crossing.md, docs/results-service.md)
ground:                      # ground-motion test (detector.parallax): a track that moves as a fixed point on the
  reject: true               # ground does (parallax from the own ship's flight) is not confirmed while it does
  min_motion_px: 4.0         # below this predicted ground motion over the track's hits the test says nothing
  tolerance: 0.25            # ground when observed and predicted motion differ by <= 25% of the prediction
  ground_amsl_m: null        # a number: height above ground = AMSL altitude minus this (flat ground of known
                             # height); null: the autopilot's height above terrain (MAVLink ALTITUDE) where
                             # it sends one, else its height above home (flat ground at home's level)
  reject_view_fixed: true    # view-fixed test: a track that holds still in the image while the airframe rocks
                             # or turns (a wheel, wing or propeller edge in view) is not confirmed while it
                             # does; needs the camera's attitude: the airframe's, or the gimbal's as
                             # camera.gimbal says (off for a gimbal that turns it in a way not given there)
threat:
  assumed_span_m: 10.0       # light aircraft; range = span / angular size
service:
  state_dir: /var/lib/below-horizon-saa
  log_fsync_interval_s: 1.0
  snapshots: false
  attitude_lost_s: 1.0       # frames without the camera's attitude this long: STATUSTEXT to the ground station
  image_motion: true         # without attitude (a link drop) tracks follow the background's image motion;
                             # camera.latency_auto measures with it (off: neither)
  weights_fast: true         # the width-16 model for CPU boards (SegNet-64 needs an accelerator for 15 Hz)
  switch_interval_s: 0.001   # GIL switch interval: the event loop (heartbeats, TIMESYNC and command answers)
                             # waits at most 1 ms for the detector thread's Python code (docs/mavlink.md)
mavlink:
  system_id: 1
  component_id: 191          # MAV_COMP_ID_ONBOARD_COMPUTER
  telemetry:
    url: udpin://0.0.0.0:14540   # MAVSDK: attitude and position from the autopilot (e.g. via mavlink-router)
  outputs:
    - url: udpout:127.0.0.1:14550  # pymavlink: detections, alerts and heartbeats to the GCS / router
      detections: true
      statustext: true
      adsb: false            # true makes ArduPilot (AVD_ENABLE) / PX4 (NAV_TRAFF_AVOID) act on detections
  signing:
    key_file: null           # 32-byte key (hex) in a 0600 file, or key_env: NAME
