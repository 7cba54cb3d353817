# projection_refined (beyond the paper): the pixels' own votes and image edges may cut
# superpixels. Every key: labelprop.config.propagation.RefinedConfig.
vote_weight: 1.0
contrast: true
max_cycles: 1
fill_depth_holes: true
