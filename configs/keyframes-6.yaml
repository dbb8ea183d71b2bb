# The keyframe scheme (detector/keyframe.py) with whole frames every 6th processed frame, everything else at
# its default: for `companion soak --config configs/keyframes-6.yaml` and `companion replay`. A new object is
# found at most 5 processed frames late (0.17 s at 30 frames/s). Scored on the evaluation suite from the cached
# whole-frame candidates (`detector evaluate --weights detector/weights/segnet16.pt --config
# configs/detector-openvino.yaml --methods segnet --keyframes 3,6 --stabilised --out reports/paper-fast`), its
# zero-false-alarm ranges are within 0.3% of every 3rd frame's or better, in pixels and in the tracking frame.
detector:
  keyframe_every: 6          # the whole frame every 6th processed frame, windows around the last candidates between
