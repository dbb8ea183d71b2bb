# The band scan (detector/keyframe.py, scan bands) with k = 3: every processed frame runs one of 3 horizontal
# bands of the frame in turn (with the network's context as margin), plus windows around the last candidates.
# A new object is found at most 2 processed frames late, as with the whole frame every 3rd frame, but every frame
# costs about the same: for `companion soak --config configs/bands.yaml` and `companion replay`.
detector:
  keyframe_every: 3
  keyframe_scan: bands
