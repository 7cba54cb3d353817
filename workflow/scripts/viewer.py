"""Rule viewer: the review page of one sequence's propagated labels, ours (OURS) in its default variant."""

from pathlib import Path

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.logs import log_to
from labelprop.viewer.page import build_page

with log_to(snakemake.log[0]) as log:
    store = FrameStore(snakemake.input.store)
    propagated = PropagatedLabels(snakemake.input.propagated, store.size)
    classes = ClassSet.from_dict(snakemake.params.classes)
    out_dir = Path(snakemake.output[0]).parent
    page = build_page(store, propagated, classes, out_dir, unseen=snakemake.params.unseen)
    log.info("%s: review page %s", store.name, page)
