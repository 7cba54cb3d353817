# The Potts CRF that decodes projection's and optical flow's superpixel scores (paper 1, eq. 1),
# by alpha-expansion. Every key: labelprop.config.propagation.CrfConfig.
potts: 2.5
no_evidence: crf
max_cycles: 1
band_px: 3
