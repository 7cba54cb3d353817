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

# Paper 1, Table III (SegNet, 4 train / 4 test sequences): training set -> (global, average
# per-class, average IoU) accuracy in %, and the training-set sizes given in Sec. IV-B.
PAPER1_TABLE3 = {
    "GT": (65.1, 50.3, 36.4),
    "Prop-small": (64.0, 46.2, 34.1),
    "Prop-large": (70.1, 49.8, 39.4),
    "GT+Prop-small": (68.1, 50.7, 40.9),
    "GT+Prop-large": (70.8, 52.5, 41.7),
}
PAPER1_TABLE3_SIZES = {"GT": 199, "Prop-small": 199, "Prop-large": 2488, "GT+Prop-small": 398, "GT+Prop-large": 2687}

# Paper 1, Table II, mean rows (%), method -> metric. The extraction scrambled the table; global is
# 93.9 (optical flow) / 96.1 (ours). Of the pairs 52.7 / 66.2 and 71.5 / 78.9 the smaller must be mean
# IoU, since a class's IoU never exceeds its accuracy (TP/(TP+FP+FN) <= TP/(TP+FN)).
PAPER1_TABLE2_MEAN = {
    "optical_flow": {"global": 93.9, "average_per_class": 71.5, "mean_iou": 52.7},
    "projection": {"global": 96.1, "average_per_class": 78.9, "mean_iou": 66.2},
}

# Paper 2, Table 1: StreamGBH against the temporally consistent segmentation, per NYU scene.
# metric -> value, metrics in the table's column order: 2D/3D undersegmentation error, 2D/3D
# segmentation accuracy, 2D/3D boundary recall, explained variation.
PAPER2_TABLE1_METRICS = (
    "ue_2d",
    "ue_3d",
    "accuracy_2d",
    "accuracy_3d",
    "boundary_2d",
    "boundary_3d",
    "explained_variation",
)
PAPER2_TABLE1 = {
    ("scene1", "streamgbh"): (12.5185, 15.695, 0.4214, 0.3942, 0.0993, 0.5365, 0.2823),
    ("scene1", "consistent"): (4.3192, 7.339, 0.8292, 0.7793, 0.2, 0.9043, 0.7835),
    ("scene2", "streamgbh"): (4.5693, 6.7917, 0.652, 0.5955, 0.1705, 0.8163, 0.7166),
    ("scene2", "consistent"): (2.1626, 2.41, 0.8332, 0.8109, 0.2531, 0.9411, 0.8581),
    ("scene3", "streamgbh"): (7.8218, 17.068, 0.5722, 0.3454, 0.1427, 0.5873, 0.4433),
    ("scene3", "consistent"): (1.6341, 3.7838, 0.8862, 0.7072, 0.2653, 0.9606, 0.7647),
    ("scene4", "streamgbh"): (3.3975, 10.6291, 0.8161, 0.7657, 0.2047, 0.8493, 0.7875),
    ("scene4", "consistent"): (1.6685, 4.6865, 0.8627, 0.7706, 0.3149, 0.954, 0.8326),
}

# Paper 2, Table 2: SVM labelling of the NYU v2 test images, class precision TP / (TP + FP + FN)
# in %, then the average per-pixel and per-class values.
PAPER2_TABLE2 = {
    "wall": 73.69,
    "floor": 81.98,
    "cabinet": 44.34,
    "bed": 49.74,
    "chair": 46.81,
    "table": 31.78,
    "window": 35.15,
    "bookshelf": 30.57,
    "picture": 37.91,
    "blinds": 37.91,
    "ceiling": 53.08,
    "tv": 22.13,
}
PAPER2_TABLE2_AVERAGES = {"per_pixel": 73.45, "per_class": 45.42}

# Paper 2, Table 3: semantic map accuracy in %, scene -> (majority vote baseline, dense CRF ours).
PAPER2_TABLE3 = {
    "scene1": (88.61, 91.73),
    "scene2": (84.50, 86.93),
    "scene3": (86.32, 88.82),
    "scene4": (78.03, 82.92),
}
PAPER2_TABLE3_AVERAGE = (84.36, 87.60)
