"""Figures for people: matplotlib, written atomically as PNG.

A module is named after what it draws: the stage or study of the same name elsewhere in the
library (figures.segnet draws nets.segnet's Table III, figures.robustness studies.robustness),
the same concept one layer up."""
