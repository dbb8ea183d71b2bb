# Fine-tuning of the shipped fast model on real clutter, as negatives and with simulated aircraft set into
# it (data.real_composites): the fast.yaml recipe started from its 8-epoch run (--init runs/fast/weights.pt,
# the weights shipped before this fine-tune, sha256 f6579b451e9a54db), with
# dense real negatives (150 crops of 96 px per real frame, about four times each frame's area) and every 3rd
# real frame held out, so `detector clutter --holdout-every 3` measures false candidates on real frames the
# model has not seen. Run:
#   detector train --config configs/train/fast.yaml --out runs/fast --negatives ../shared/real-backgrounds --epochs 8
#   detector train --config configs/train/fast-realcomp.yaml --init runs/fast/weights.pt \
#       --negatives ../shared/real-backgrounds --out runs/fast-realcomp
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
