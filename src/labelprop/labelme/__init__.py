"""LabelMe round trip: annotate keyframes in LabelMe, review propagated labels there, feed corrections back.

- `read`: LabelMe JSON (polygon / rectangle shapes with class names) -> label map of a frame.
- `trace`: label map -> LabelMe shapes (contours traced with OpenCV, holes kept, specks dropped,
  polygons simplified within a tolerance).
- `polygons`: LabelMe shapes (polygons, rectangles) rasterised into a label map, shared by the
  readers of datasets whose annotations are LabelMe polygons (SUN3D, NYU's raw names).
- `annotation_folder`: the folder of LabelMe files a user annotates (`labelprop suggest` writes
  empty ones; a file with shapes is an annotation), and the keyframe record the workflow's label
  readers take as input.
- `exchange`: export a propagation output as one JSON per frame; import (corrected) JSON files
  into a frame store as annotated keyframes, or drop the keyframes whose file was deleted.
CLI: `python -m labelprop.labelme export|import ...`.

The package itself imports nothing, so the workflow reads the keyframe record
(`annotation_folder`) without loading scikit-image: import each name from its module.
"""
