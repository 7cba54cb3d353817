"""Calibrated per-pixel confidence: does a propagated label with confidence 0.8 turn out right
80 % of the time? Confidence maps are uint8 (labelprop.io.propagated), so every question
about them is answered from one histogram per method: pixels per confidence value, right and
wrong (labelprop.calibration.counts). The held-out data to fit on come from the propagation
keyframes alone, each propagated from the others (labelprop.calibration.holdout); a monotone
map is fitted to them (labelprop.calibration.fit) and the expected calibration error before and
after it is measured on the evaluation frames (labelprop.calibration.ece).

The package itself imports nothing, so counting confidences does not load scikit-learn:
import each name from its module.
"""
