"""Rules render and render_clean: one synthetic scene's frames, ground truth and poses; for
render without annotations (rule ingest annotates them:
labelprop.datasets.generate.annotate_synthetic_store), for render_clean (a short sequence of the
clean world, the baseline column of the sensor realism table) annotated at once."""

from labelprop.classes import ClassSet
from labelprop.datasets.generate import write_synthetic_sequence
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    write_synthetic_sequence(
        snakemake.output[0],
        snakemake.params.spec,
        snakemake.params.dataset,
        ClassSet.from_dict(snakemake.params.classes),
        annotated=snakemake.params.annotated,
    )
