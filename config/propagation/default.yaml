# Which frames propagation labels (paper 1, III-B). Every key: labelprop.config.propagation.PropagationConfig.
# Projection labels every frame_every-th frame; Table II's dense protocol scores every
# score_every-th frame (1 s at 30 Hz) and every evaluation frame.
frame_every: 5
score_every: 30
