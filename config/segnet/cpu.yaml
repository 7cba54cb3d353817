# CPU default: a narrow 4-stage SegNet at 96x64 so Table III's 35 models (five training sets
# under paper 1's schedule, the two Prop-large sets again under the equal budget, five seeds
# each) train in about 14 minutes of job time on 2 cores (59 ms per iteration on one core).
# Same loss, class balancing and learning rate as paper 1; Adam instead of SGD and a step
# decaying to 0 so a few hundred iterations converge (paper: 40k / 50k SGD iterations); one
# short run from scratch lands within several points of another seed's, hence five seeds and
# paired tests.
# These are the schema's defaults (labelprop.config.segnet.SegnetConfig, docs/config.md):
# this option changes none of them; segnet=paper changes what it lists.
