# Semantic mapping (paper 2, sections 3.4, 4, 5.3): segment features + probabilistic SVM,
# semantic transfer, voxel fusion, majority vote (baseline) and dense CRF (ours). Every key and
# its default: labelprop.config.mapping.MappingConfig (docs/config.md); this option changes none
# of them. mapping.classifier.protocol=nyu_labelled (paper 2's protocol) needs the real labelled
# set: set mapping.classifier.nyu_labelled_mat and nyu_splits_mat.
