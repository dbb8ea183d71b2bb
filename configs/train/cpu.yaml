# The paper's recipe scaled to about an hour on 2 CPU cores (channels_last + bf16 autocast):
# same network (SegNet-64), class-weighted loss, He init, SGD with momentum 0.9 and L2 0.0005, the same
# flips and +-10 px translations. Smaller crops (96 px instead of 200), fewer epochs, every 5th frame of
# the training suite, and a higher initial learning rate with cosine decay to make up for the far
# shorter schedule. Real clutter negatives: pass --negatives ../shared/real-backgrounds.
model: {width: 64, depth: 3, convs_per_stage: 2}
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
