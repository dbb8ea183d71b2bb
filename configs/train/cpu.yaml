# The paper's training recipe (Proposed System > Training and Labelling): SegNet-64, 200x200 crops around
# the aircraft, class-weighted loss, MSRA init, SGD momentum 0.9, lr 0.001, L2 0.0005, up to 200 epochs,
# random left/right reflection and +-10 px X/Y translation. Data: the simulator's training suite.
model:
  width: 64
  depth: 3
  convs_per_stage: 2
data:
  suite: configs/suites/train.yaml
  crop_px: 200
  frame_stride: 2
  aircraft_crops_per_frame: 1
  background_crops_per_frame: 0.3
  vehicle_crops_per_frame: 0.3
  clutter_crops_per_frame: 0.3
  val_fraction: 0.15
optim:
  lr: 0.001
  momentum: 0.9
  weight_decay: 0.0005
  epochs: 200
  batch_size: 8
  scheduler: none
  class_weighting: median_frequency
augment:
  hflip: true
  translate_px: 10
runtime:
  seed: 0
  device: auto
  precision: auto      # bf16 autocast where the hardware has it (CPU AMX/AVX-512 bf16, CUDA)
  channels_last: true
