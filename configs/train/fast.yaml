# The fast variant for CPU companion boards: the cpu.yaml recipe on a width-16 SegNet (same stages,
# pooling and unpooling; a quarter of the filters, about a sixteenth of the multiply-adds).
model: {width: 16, depth: 3, convs_per_stage: 2}
data:
  suite: configs/suites/train.yaml
  crop_px: 96
  frame_stride: 5
  aircraft_crops_per_frame: 1
  background_crops_per_frame: 0.5
  vehicle_crops_per_frame: 0.5
  clutter_crops_per_frame: 1.0
  val_fraction: 0.12
  cache_dir: runs/cache
  workers: 2
  negatives_per_frame: 20
optim:
  lr: 0.01
  momentum: 0.9
  weight_decay: 0.0005
  epochs: 8
  batch_size: 16
  scheduler: cosine
  class_weighting: median_frequency
augment: {hflip: true, translate_px: 10}
runtime: {seed: 0, device: auto, precision: auto, channels_last: true}
