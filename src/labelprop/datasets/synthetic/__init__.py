"""Synthetic RGB-D sequences: procedural furnished rooms, ray cast with Open3D, seen by a
hand-held Kinect-like camera. The built-in dataset, so the pipeline runs with no download.

    from labelprop.datasets.synthetic.render import render_sequence
    from labelprop.datasets.synthetic.scene import build_scene
    scene = build_scene(seed, settings)
    for frame in render_sequence(scene, n_frames, seed, settings): ...

The package itself imports nothing, so the workflow checks `settings` without loading Open3D.
"""
