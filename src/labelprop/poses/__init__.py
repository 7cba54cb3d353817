"""Camera poses: feature visual odometry (paper 2), dense RGB-D odometry, ICP, trajectory error.

The package itself imports nothing, so reading a trajectory or its error does not load Open3D:
import each name from its module.
"""
