# Optical-flow baseline (paper 1, IV-A): flow k -> k-1, eq. 4 unary, the `crf` group's CRF.
# Every key: labelprop.config.propagation.OpticalFlowConfig.
flow: dis
dis_preset: medium
hsv_bins: [8, 4, 4]
combine: sum
