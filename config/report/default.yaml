figure_frames: 4
