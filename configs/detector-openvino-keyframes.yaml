# The evaluation's detector as the service runs it: configs/detector-openvino.yaml with the keyframe scheme
# of configs/companion.yaml (the whole frame every 3rd frame, 160 px windows around the last candidates
# between). `detector evaluate --config configs/detector-openvino-keyframes.yaml` scores it as segnet-k3.
detector:
  backend: openvino
  precision: auto
  threshold: 0.999
  keyframe_every: 3
