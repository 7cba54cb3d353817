"""Figures for people: matplotlib, written atomically as PNG."""
