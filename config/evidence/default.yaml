# Which pixels have keyframe evidence, and what a user gets where none does (unlabelled, class 0,
# by default). Every key and its default: labelprop.config.propagation.EvidenceConfig
# (docs/config.md); this option changes none of them. Override one, e.g. evidence.unseen=fill.
