"""Studies: experiments built on the stages and their tables, each answering one question.

sweeps (a parameter against Table II), robustness (accuracy against pose noise, misregistration
and keyframe spacing), annotation_budget* (accuracy against annotated keyframes, uniform against
suggested), speed (where a run's time went), world_comparison (clean against realistic synthetic
world) and mapping_comparison (paper 2 under its conditions). They sit above evaluation, whose
tables they read, and below figures and reporting."""
