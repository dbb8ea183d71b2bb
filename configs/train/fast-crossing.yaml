# The shipped fast model, fine-tuned once more with aircraft seen side-on: the fast-realcomp.yaml recipe
# (real clutter as negatives and with simulated aircraft set in, every 3rd real frame held out) on the
# training suite with its crossing encounters (train25-train30: a second aircraft crossing the view 600-3000 m
# away, the aspect the head-on encounters never show; before them the shipped model had seen aircraft only
# nose-on or tail-on). data.val_fraction 0.1 keeps the validation encounters those of the earlier runs
# (train22-train24, two of them with a crossing aircraft). Run:
#   detector train --config configs/train/fast-crossing.yaml --init W \
#       --negatives ../shared/real-backgrounds --out runs/fast-crossing
# where W is the fast-realcomp weights (sha256 f35e7b6b1b31d210, shipped before this fine-tune).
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
  negatives_composite_fraction: 0.3  # 30% of the real crops also get a simulated aircraft (positives in real clutter)
optim:
  lr: 0.003
  momentum: 0.9
  weight_decay: 0.0005
  epochs: 3
  batch_size: 16
  scheduler: cosine
  class_weighting: median_frequency
augment: {hflip: true, translate_px: 10}
runtime: {seed: 0, device: auto, precision: auto, channels_last: true}
