"""Rule figure_fig5: paper 1's Fig. 5, an object leaving the view and coming back, RGB / OF / ours."""

import logging

from labelprop.classes import ClassSet
from labelprop.figures.fig5 import fig5_strip, pick_event, snap_to_labelled
from labelprop.io import FrameStore
from labelprop.io.propagated import PropagatedLabels
from labelprop.logs import log_to
from labelprop.split import read_split

with log_to(snakemake.log[0]):
    sequences = snakemake.params.sequences
    stores = {s: FrameStore(p) for s, p in zip(sequences, snakemake.input.stores)}
    splits = {s: read_split(p) for s, p in zip(sequences, snakemake.input.splits)}
    event = pick_event(stores, splits)
    store = stores[event.sequence]
    at = sequences.index(event.sequence)
    runs = {
        "OF": PropagatedLabels(snakemake.input.flow[at], store.size),
        "Ours": PropagatedLabels(snakemake.input.ours[at], store.size),
    }
    labelled = set.intersection(*(set(run.frames) for run in runs.values()))
    event = snap_to_labelled(event, store.frame_ids, labelled)
    accuracy = fig5_strip(store, ClassSet.from_dict(snakemake.params.classes), event, runs, snakemake.output[0])
    logging.getLogger("labelprop").info(
        "Fig. 5: %s instance %d frames %s; instance-pixel accuracy %s",
        event.sequence,
        event.instance,
        event.frames,
        accuracy,
    )
