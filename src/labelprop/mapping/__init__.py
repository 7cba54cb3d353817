"""Paper 2's labelled voxel maps: which frames are mapped (frames), their segments fused into
voxels (fusion), per-voxel class evidence (evidence), labelled by majority vote or the dense CRF
(vote, labelling), scored and written per scene (semantic_map, map_scene, map_files), and the
ablation's cells (ablation)."""
