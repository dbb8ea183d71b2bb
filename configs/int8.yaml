# The service's band scan (one of 6 bands per frame, as configs/companion.yaml) with the INT8 network
# (detector.precision int8: the shipped detector/weights/segnet16-int8.xml). Faster than fp32 on a CPU without
# bf16, and less accurate on near aircraft and on real flying objects: docs/int8.md. For `companion soak
# --config configs/int8.yaml` and `companion replay`; set the key in a service config to fly it.
detector:
  precision: int8
  keyframe_every: 6
  keyframe_scan: bands
