# @package _global_
# Robustness curves (docs/robustness.md): Table II's accuracy of ours (projection_refined), its
# ablation projection and optical flow against pose noise, depth-to-colour misregistration and
# keyframe spacing, tables/robustness.{csv,md,html} and figures/robustness.png. Its own world, so
# its own folder:
#   snakemake -j2 all --config 'overrides=["experiment=robustness"]'     (make reproduce-robustness)
# Every point is a cached propagation variant; adding a value to a list runs only that point.
#
# The sensor is perfectly registered (no built-in depth misregistration) and propagation reads
# the renderer's exact poses, so 0 cm / 0 deg / 0 px is an error-free start and each axis adds
# only the error it names. Four sequences of 161 frames (5.3 s at 30 Hz) at 640x480, 9 grid
# keyframes every 20 frames (0.67 s) and 6 annotated evaluation-only frames between them; the
# splits of the three ratios below (split_ratio) propagate from 3 / 5 / 7 keyframes (2.67 / 1.33 / 0.89 s
# apart on average). Table II's dense protocol scores every 15th frame and every evaluation frame
# (ours labels only these: frame_every = score_every); all sequences are test sequences, so no SegNet.
#
# Cost (one core, 640x480: render+ingest 0.15 s/frame, superpixels 0.12, projection 0.45 and
# projection_refined 0.6 per labelled frame, optical flow 0.35 over every frame), per sequence:
#   render + superpixels        161 x (0.15 + 0.12)                                    =  43 s
#   both projection methods     12 at split.ratio x 16 frames + 20 (0.25) + 18 (0.5)
#                               = 230 labelled frames x (0.45 + 0.6)                   = 242 s
#   Table II's other rows       projection_paper, projection_votes: 2 x 16 x 0.45      =  14 s
#   optical flow                3 splits x 161 x 0.35                                  = 169 s
#   realism's clean render      30 x 0.15                                              =   5 s
# = 473 s per sequence, 1890 s for four; about 190 jobs at ~4 s start-up each add 760 s and
# the tables ~60 s: ~2700 core-seconds, ~23 min on 2 cores (budget: 30 min). No lower
# resolution was needed.
defaults:
  - override /poses: gt
  - _self_

results: results_robustness

experiment:
  name: robustness
  propagation_sequences:
    - {name: robust-1, role: test, frames: 161, keyframes: 9, seed: 21, evaluation_frames: 6}
    - {name: robust-2, role: test, frames: 161, keyframes: 9, seed: 22, evaluation_frames: 6}
    - {name: robust-3, role: test, frames: 161, keyframes: 9, seed: 23, evaluation_frames: 6}
    - {name: robust-4, role: test, frames: 161, keyframes: 9, seed: 24, evaluation_frames: 6}
  robustness:
    translation_cm: [0, 1, 2, 5, 10]  # pose noise: exact distance, random direction per frame
    rotation_deg: [0, 0.5, 1, 2]      # pose noise: exact angle, random axis per frame
    shift_px: [0, 2, 4, 6, 8]         # depth moved right of colour (the built-in default is 8 px)
    split_ratio: [0.25, 0.5, 0.75]    # split.ratio's kind; x = the split's mean seconds between propagation keyframes
dataset:
  render:
    depth_registration_px: [0.0, 0.0]
poses:
  table: false  # propagation reads the exact poses; the estimated-trajectory table is the default experiment's
propagation:
  frame_every: 15
  score_every: 15
segnet:
  sets:
    prop_large_every: 15  # must be a multiple of frame_every; no SegNet runs here
