"""Rule mapping_table3_ablation: paper 2's Table 3 taken apart, its claims tested, and their reading."""

import numpy as np

from labelprop.evaluation.mapping_ablation import ablation_table, claim_tests, reading
from labelprop.io.artifacts import read_json
from labelprop.io.atomic import atomic_write_text
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.mapping.cells import cells

with log_to(snakemake.log[0]) as log:
    scenes, names = snakemake.params.scenes, snakemake.params.cells
    metrics = {}
    for path, (scene, name) in zip(snakemake.input.cells, [(s, n) for s in scenes for n in names]):
        metrics[(name, scene)] = read_json(path, "ablation cell metrics", "mapping_cell")
    accuracy = {key: m["accuracy"] for key, m in metrics.items()}
    truth_counts = {s: np.asarray(metrics[(names[0], s)]["truth_counts"], dtype=np.int64) for s in scenes}
    table = ablation_table(cells(), scenes, accuracy, truth_counts)
    tests = claim_tests(table, scenes)
    csv, md, tests_csv, reading_md = snakemake.output
    write_table(
        table,
        csv,
        md,
        title="Table 3 ablation: semantic map accuracy in % per cell (paper 2)",
        notes="segments: independent (per-frame Felzenszwalb), consistent (ours), consistent_nocarry (ours without "
        "carried segments). scores: svm, transferred (equation 2), oracle (each segment's true majority class: a "
        "ceiling, not a method). fusion: vote (majority of the pixels' most probable classes) or the dense CRF over "
        "the geometric mean of equation 4, the arithmetic mean, or the vote fractions. Accuracy over the voxels with "
        "known ground truth; mean = mean over the scenes, ci_low / ci_high its 95 % t-interval over the scenes. "
        "Claims (paired by scene; p before and after Holm's correction over the family of claims, the smallest gain "
        "the scenes could detect, and which holds): mapping_table3_ablation_tests.csv and its reading.",
    )
    atomic_write_text(tests_csv, tests.to_csv(index=False, float_format="%.4g"))
    atomic_write_text(reading_md, reading(table, tests, scenes))
    log.info("%d cells x %d scenes", len(names), len(scenes))
