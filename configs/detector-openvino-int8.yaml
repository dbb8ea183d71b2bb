# The detector on OpenVINO with the INT8 network: detector.precision int8 runs the INT8 model exported beside
# the weights (detector/weights/segnet16-int8.xml for the shipped width-16 weights; `detector export --format
# openvino --int8 --out <the weights' folder>` for others). Its accuracy against fp32: docs/int8.md.
detector:
  backend: openvino
  precision: int8
  threshold: 0.999
