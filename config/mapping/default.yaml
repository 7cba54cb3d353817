voxel_size: 0.05
