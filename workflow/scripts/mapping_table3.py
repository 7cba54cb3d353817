"""Rule mapping_table3: paper 2's Table 3 (semantic map accuracy, majority vote vs dense CRF)."""

from labelprop.evaluation.mapping_table3 import claim, table3
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.logs import log_to

with log_to(snakemake.log[0]) as log:
    rows = []
    for spec, path in zip(snakemake.params.specs, snakemake.input.metrics):
        m = read_json(path, "map metrics", "mapping_map")
        rows.append({"scene": spec["name"], "paper_scene": spec.get("paper_name") or spec["name"], **m})
        log.info(
            "%s: dense CRF %.3f s for %d voxels (timings stay out of the table)",
            spec["name"],
            m["crf_seconds"],
            m["voxels"],
        )
    table = table3(rows)
    bounds = (
        " floor: every voxel labelled with the class most frequent among the other scenes' voxels. ceiling_oracle "
        "(ORACLE, reads the ground truth): the consistent segments, each given its true majority class, fused by "
        "majority vote. *_ci_low / *_ci_high: 95 % t-interval of the average over the scenes."
        if "ceiling_oracle" in table.columns
        else ""
    )
    write_table(
        table,
        snakemake.output[0],
        snakemake.output[1],
        title="Table 3: semantic mapping accuracy in % (paper 2)",
        notes="Accuracy of the voxel labels against each voxel's ground truth (majority ground-truth class of the "
        "pixels fused into it; unknown voxels left out). baseline: independent segments + SVM, majority vote; "
        "ours: consistent segments + semantic transfer, dense CRF. The dense CRF's time per map is in the "
        "mapping_map log and benchmark, not here (tables of two identical runs are byte-identical). "
        "paper_*: paper 2's NYU v2 scenes." + bounds + "\n\n" + claim(table),
    )
