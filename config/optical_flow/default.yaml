# Optical-flow baseline (paper 1, IV-A): flow k -> k-1, eq. 4 unary, the `crf` group's CRF.
# Every key and its default: labelprop.config.propagation.OpticalFlowConfig (docs/config.md);
# this option changes none of them.
