# The detector on OpenVINO with hysteresis: candidates down to p(aircraft) 0.9 as well as the paper's 0.999;
# one under 0.999 only continues a live track (docs/results-hold.md).
detector:
  backend: openvino
  precision: auto
  threshold: 0.999
  hold_threshold: 0.9
