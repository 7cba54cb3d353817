"""Semantic scores of segments (paper 2, 3.4): features, probabilistic SVM, semantic transfer.

The package itself imports nothing: import each name from its module.
"""
