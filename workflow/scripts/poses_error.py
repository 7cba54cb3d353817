"""Rule poses_error: trajectory error of each estimated trajectory of a sequence, and its plot."""

from labelprop.figures.trajectory import plot_trajectories
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.poses.error_table import sequence_errors, write_errors

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    methods = snakemake.params.methods
    errors, trajectories = sequence_errors(
        store,
        dict(zip(methods, snakemake.input.poses)),
        dict(zip(methods, snakemake.input.status)),
        snakemake.params.delta,
    )
    write_errors(errors, snakemake.output.error)
    plot_trajectories(store.name, trajectories, errors, snakemake.output.figure)
