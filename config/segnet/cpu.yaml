# CPU default: a narrow 4-stage SegNet at 96x64 so Table III's 35 models (five training sets
# under paper 1's schedule, the two Prop-large sets again under the equal budget, five seeds
# each) train in about 14 minutes of job time on 2 cores (59 ms per iteration on one core).
# Same loss, class balancing and learning rate as paper 1; Adam instead of SGD and a step
# decaying to 0 so a few hundred iterations converge (paper: 40k / 50k SGD iterations); one
# short run from scratch lands within several points of another seed's, hence five seeds and
# paired tests.
name: cpu
network:
  widths: [12, 24, 48, 96]
  convs: [2, 2, 2, 2]
  width: 96
  height: 64
training:
  batch_size: 4
  optimizer: adam
  lr: 0.001
  lr_schedule: poly
  lr_power: 0.9
  momentum: 0.9
  weight_decay: 0.0005
  hflip: true
  class_balancing: median_frequency
  checkpoint_every: 50
  cache_images: true
schedule:
  iterations_small: 300
  iterations_large: 375
  equal_iterations: 300
  seeds: [0, 1, 2, 3, 4]
  trainsets: [gt, prop-small, prop-large, gt+prop-small, gt+prop-large]
sets:
  prop_small_seed: 0
  prop_large_every: 5
compute:
  device: auto
  num_threads: 1
evaluation:
  batch_size: 8
resources:
  train_mem_mb: 3000
  train_runtime_min: 30
figure_frames: 3
