# Paper 1's setting: full VGG16-width SegNet at 640x480, SGD with lr 0.001, 40 000 iterations
# (GT, Prop-small, GT+Prop-small) and 50 000 (Prop-large, GT+Prop-large). Needs a GPU.
name: paper
network:
  widths: [64, 128, 256, 512, 512]
  convs: [2, 2, 3, 3, 3]
  width: 640
  height: 480
training:
  optimizer: sgd
  lr_schedule: constant
  checkpoint_every: 1000
  cache_images: false
schedule:
  iterations_small: 40000
  iterations_large: 50000
  equal_iterations: 40000
  seeds: [0]
compute:
  num_threads: 2
evaluation:
  batch_size: 4
resources:
  train_mem_mb: 16000
  train_runtime_min: 2880
