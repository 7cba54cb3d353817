"""Sensor realism: how close the synthetic frames come to a real Kinect.

statistics measures (on arrays, through one frame source for real and synthetic data),
comparison builds the table and the reference file, and `python -m labelprop.realism` is the
command that measures a recording. It sits above datasets (it reads their frames) and
propagation (the colour conversion of the optical-flow baseline)."""
