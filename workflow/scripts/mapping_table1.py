"""Rule mapping_table1: paper 2's Table 1 (StreamGBH against the consistent segmentation, with controls)."""

from labelprop.evaluation.mapping_table1 import TABLE1_NOTES, table1
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    rows = []
    for spec, path in zip(snakemake.params.specs, snakemake.input.metrics):
        for method, scores in read_json(path, "segmentation metrics", "segmentation_metrics").items():
            rows.append(
                {
                    "scene": spec["name"],
                    "paper_scene": spec.get("paper_name") or spec["name"],
                    "method": method,
                    **scores,
                }
            )
    write_table(
        table1(rows),
        snakemake.output[0],
        snakemake.output[1],
        title="Table 1: StreamGBH against the temporally consistent segmentation (paper 2)",
        notes=TABLE1_NOTES,
    )
