# configs/detector-openvino.yaml with detector.pair_filter: both: frames low-passed along rows and columns
# ([1, 4, 6, 4, 1] / 16) before the network, for a source with a 2-px pattern (detector/pairs.py). For
# `detector clutter` and `detector evaluate --config`: what the filter gains on real frames and costs on the suite
# (docs/results.md, real clutter).
detector:
  backend: openvino
  precision: auto
  threshold: 0.999
  pair_filter: both
