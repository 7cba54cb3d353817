# Paper 1's setting: full VGG16-width SegNet at 640x480, SGD with lr 0.001, 40 000 iterations
# (GT, Prop-small, GT+Prop-small) and 50 000 (Prop-large, GT+Prop-large). Needs a GPU.
name: paper
network:
  widths: [64, 128, 256, 512, 512]
  convs: [2, 2, 3, 3, 3]
  width: 640
  height: 480
training:
  batch_size: 4
  optimizer: sgd
  lr: 0.001
  lr_schedule: constant
  lr_power: 0.9
  momentum: 0.9
  weight_decay: 0.0005
  hflip: true
  class_balancing: median_frequency
  checkpoint_every: 1000
  cache_images: false
schedule:
  iterations_small: 40000
  iterations_large: 50000
  equal_iterations: 40000
  seeds: [0]
  trainsets: [gt, prop-small, prop-large, gt+prop-small, gt+prop-large]
sets:
  prop_small_seed: 0
  prop_large_every: 5
compute:
  device: auto
  num_threads: 2
evaluation:
  batch_size: 4
resources:
  train_mem_mb: 16000
  train_runtime_min: 2880
figure_frames: 3
