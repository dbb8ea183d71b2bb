# The shipped fast model fine-tuned for compressed frames: the fast-crossing.yaml recipe (the same crops, real
# clutter negatives and composites, the same validation encounters) with half the training crops passed
# through JPEG at a quality drawn from 40-95, so the codec's 8x8 block edges and ringing in ground clutter
# become background (a USB camera's MJPEG, a stream's compression; docs/results-jpeg.md measured the model
# without it). Validation crops stay uncompressed. Run:
#   detector train --config configs/train/fast-jpeg.yaml --init detector/weights/segnet16.pt \
#       --negatives ../shared/real-backgrounds --out runs/fast-jpeg
model: {width: 16, depth: 3, convs_per_stage: 2}
data:
  suite: configs/suites/train.yaml
  crop_px: 96
  frame_stride: 5
  aircraft_crops_per_frame: 1
  background_crops_per_frame: 0.5
  vehicle_crops_per_frame: 0.5
  clutter_crops_per_frame: 1.0
  val_fraction: 0.1
  cache_dir: runs/cache
  workers: 2
  negatives_per_frame: 150
  negatives_holdout_every: 3
  negatives_composite_fraction: 0.3
optim:
  lr: 0.003
  momentum: 0.9
  weight_decay: 0.0005
  epochs: 3
  batch_size: 16
  scheduler: cosine
  class_weighting: median_frequency
augment: {hflip: true, translate_px: 10, jpeg_fraction: 0.5, jpeg_quality: [40, 95]}
runtime: {seed: 0, device: auto, precision: auto, channels_last: true}
