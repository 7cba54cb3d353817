"""Label propagation from annotated keyframes (paper 1, III-B).

Shared parts any method reuses: `keyframes` (which keyframes feed a frame), `votes`
(superpixel scores F from per-pixel votes), `decode` (Potts CRF -> labels + confidence),
`variant` (output path names); the propagated-label folder format is `labelprop.io.propagated`.
Methods: `projection` (3D back-projection through camera poses; `propagate.propagate_projection`)
and the `optical_flow` baseline (flow k -> k-1, eq. 4; `optical_flow_run.propagate_optical_flow`).

The package itself imports nothing: the workflow plans its jobs from `variant` and `table2_runs`
without loading OpenCV, SciPy or PyMaxflow, so import each name from its module.
"""
