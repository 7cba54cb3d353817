# Label propagation (paper 1, III-B): keyframe labels -> 3D -> frame k, pooled per superpixel,
# Potts CRF (weight potts) by alpha-expansion. Every key: labelprop.config.propagation.
method: projection
potts: 2.5
occlusion: depth
no_evidence: crf
max_cycles: 2
