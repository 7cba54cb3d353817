# Label propagation (paper 1, III-B): keyframe labels -> 3D -> frame k, pooled per superpixel,
# Potts CRF (weight potts) by alpha-expansion. Every key: labelprop.config.propagation.
method: projection
potts: 2.5
occlusion: depth
no_evidence: crf
max_cycles: 1
# Optical-flow baseline (paper 1, IV-A): flow k -> k-1, eq. 4 unary, the same CRF as above.
optical_flow:
  flow: dis
  dis_preset: medium
  hsv_bins: [8, 4, 4]
  combine: sum
# Table II's dense protocol: every 30th frame (1 s at 30 Hz) and every evaluation frame.
score_every: 30
# projection_refined (beyond the paper): the pixels' own votes and image edges may cut superpixels.
refined:
  vote_weight: 1.0
  contrast: true
  max_cycles: 1
  fill_depth_holes: true
