# The keyframe scheme (detector/keyframe.py) on, everything else at its default: for
# `companion soak --config configs/keyframes.yaml` and `companion replay --config configs/keyframes.yaml`.
# In a service config set the same key in its detector section.
detector:
  keyframe_every: 3          # the whole frame every 3rd processed frame, windows around the last candidates between
