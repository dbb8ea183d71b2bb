# The detector on OpenVINO in fp32 on any CPU: the engine docs/results-service.md was made with (on a CPU
# without bf16, where configs/detector-openvino.yaml's auto is fp32), for evaluations compared with it.
detector:
  backend: openvino
  precision: fp32
  threshold: 0.999
