# Which pixels have keyframe evidence (what a user gets where none does is user_labels.unseen,
# unlabelled by default). Every key and its default: labelprop.config.propagation.EvidenceConfig
# (docs/config.md); this option changes none of them. Override one, e.g. evidence.reach_px=4.
