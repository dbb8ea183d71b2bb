# The band scan (detector/keyframe.py, scan bands) with k = 6: one of 6 horizontal bands per processed frame,
# plus windows around the last candidates; a new object is found at most 5 processed frames late (0.33 s at
# 15 frames/s). For `companion soak --config configs/bands-6.yaml` and `companion replay`.
detector:
  keyframe_every: 6
  keyframe_scan: bands
