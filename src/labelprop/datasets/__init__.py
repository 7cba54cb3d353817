"""Datasets: everything that turns a source of RGB-D frames into a frame store."""
