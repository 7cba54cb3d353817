# projection_refined (beyond the paper): the pixels' own votes and image edges may cut
# superpixels. Every key and its default: labelprop.config.propagation.RefinedConfig
# (docs/config.md); this option changes none of them.
