# Which frames propagation labels (paper 1, III-B). Every key and its default:
# labelprop.config.propagation.PropagationConfig (docs/config.md); this option changes none of them.
# Projection labels every frame_every-th frame; Table II's dense protocol scores every
# score_every-th frame (1 s at 30 Hz) and every evaluation frame.
