# The Potts CRF that decodes projection's and optical flow's superpixel scores (paper 1, eq. 1),
# by alpha-expansion. Every key and its default: labelprop.config.propagation.CrfConfig
# (docs/config.md); this option changes none of them. Override one, e.g. crf.potts=5.0.
