"""SegNet on propagated labels (paper 1, Sec. IV-B): network, class weights, training sets,
training loop with checkpoints, inference.

The package itself imports nothing, so planning which models to train (`planned`) does not load
torch: import each name from its module.
"""
