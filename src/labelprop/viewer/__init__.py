"""The review page (results/viewer/<sequence>/index.html): a frame slider and player over the
colour video with the propagated labels, their confidence, ground truth or the low-confidence
pixels overlaid, keyframes and per-frame accuracy on the timeline. `labelprop review` builds it.

The package itself imports nothing: import each name from its module.
"""
