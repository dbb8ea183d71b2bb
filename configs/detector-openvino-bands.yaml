# The evaluation's detector as the service runs it: configs/detector-openvino.yaml with the band scan of
# configs/companion.yaml (one of 6 horizontal bands per frame in turn, 160 px windows around the last
# candidates). `detector evaluate --config configs/detector-openvino-bands.yaml` scores it as segnet-b6.
detector:
  backend: openvino
  precision: auto
  threshold: 0.999
  keyframe_every: 6
  keyframe_scan: bands
