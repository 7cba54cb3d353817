"""LabelMe round trip: annotate keyframes in LabelMe, review propagated labels there, feed corrections back.

- `read`: LabelMe JSON (polygon / rectangle shapes with class names) -> label map of a frame.
- `trace`: label map -> LabelMe shapes (contours traced with OpenCV, holes kept, specks dropped,
  polygons simplified within a tolerance).
- `exchange`: export a propagation output as one JSON per frame; import (corrected) JSON files
  into a frame store as annotated keyframes.
CLI: `python -m labelprop.labelme export|import ...`.
"""

from labelprop.labelme.exchange import export_propagated, import_keyframes
from labelprop.labelme.read import labelme_document, read_labelme
from labelprop.labelme.trace import trace_shapes

__all__ = ["export_propagated", "import_keyframes", "labelme_document", "read_labelme", "trace_shapes"]
