"""Numbers published in the two papers, printed beside ours in every table.

Paper 1: Reza et al., Label Propagation in RGB-D Video (SUN3D). Paper 2: Spatio-temporally
consistent semantic mapping (NYU Depth v2).
"""

# Paper 1, Table I: sequence -> (frames, KF-all, KF-prop, KF-eval)
PAPER1_TABLE1 = {
    "hotel-umd": (1869, 82, 62, 20),
    "hv-c5": (2063, 24, 18, 6),
    "studyroom": (3322, 49, 37, 12),
    "mit-32": (5444, 109, 82, 27),
    "dorm": (2675, 56, 42, 14),
    "hv-c6": (961, 25, 19, 6),
    "hv-c8": (1003, 23, 18, 5),
    "mit-lab": (1906, 13, 10, 3),
}
