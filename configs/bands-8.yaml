# The band scan (detector/keyframe.py, scan bands) with k = 8: one of 8 horizontal bands per processed frame,
# plus windows around the last candidates; a new object is found at most 7 processed frames late (0.23 s at
# 30 frames/s). For `companion soak --config configs/bands-8.yaml` (a 30 Hz camera) and `companion replay`.
detector:
  keyframe_every: 8
  keyframe_scan: bands
