# Later stages use Open3D's dense RGB-D odometry (hybrid photometric + depth term), chained.
defaults:
  - estimation
  - _self_

method: rgbd_odometry
