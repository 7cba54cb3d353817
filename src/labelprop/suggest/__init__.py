"""Which frame to annotate next (`labelprop suggest`): beyond the papers, which take keyframes at
a fixed spacing. From the frames annotated so far, pick greedily the frames whose 3D footprint
covers most of what their propagation targets still need (labelprop.suggest.greedy), and write
them as empty LabelMe files ready to open (labelprop.labelme.annotation_folder).

The package itself imports nothing: import each name from its module.
"""
