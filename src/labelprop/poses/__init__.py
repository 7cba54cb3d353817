"""Camera poses: feature visual odometry (paper 2), dense RGB-D odometry, ICP, trajectory error."""

from labelprop.poses.chain import FLAGS, Frame, FrameStatus, chain_trajectory, make_frame
from labelprop.poses.estimate import ESTIMATED, METHODS, PoseResult, estimate_frames, estimate_store, write_result
from labelprop.poses.rigid import RigidFit, kabsch, ransac_rigid
from labelprop.poses.trajectory_error import path_length, trajectory_error

__all__ = [
    "ESTIMATED",
    "FLAGS",
    "Frame",
    "FrameStatus",
    "METHODS",
    "PoseResult",
    "RigidFit",
    "chain_trajectory",
    "estimate_frames",
    "estimate_store",
    "kabsch",
    "make_frame",
    "path_length",
    "ransac_rigid",
    "trajectory_error",
    "write_result",
]
