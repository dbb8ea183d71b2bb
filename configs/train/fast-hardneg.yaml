# The shipped fast model fine-tuned on its own false candidates in real clutter: the fast-crossing.yaml recipe
# (the same simulated crops, real clutter negatives and composites, every 3rd real frame held out, the same
# validation encounters) plus hard negatives. The shipped model is run over the real training frames at every
# pixel phase; each place it answers p(aircraft) > 0.99 off a flying object (street lamps, roof edges, posts:
# what companion hover-clutter confirmed as false tracks) gives 3 crops around it. The birds the index does
# not label (configs/real-backgrounds-unlabelled.json) are kept out of every real crop. Run:
#   detector train --config configs/train/fast-hardneg.yaml --init detector/weights/segnet16.pt \
#       --negatives ../shared/real-backgrounds --out runs/fast-hardneg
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
  negatives_unlabelled: configs/real-backgrounds-unlabelled.json
  negatives_hard_weights: detector/weights/segnet16.pt
  negatives_hard_per_candidate: 3
  negatives_hard_threshold: 0.99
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
