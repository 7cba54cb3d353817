"""Rule mapping_table2: paper 2's Table 2 (segment classifier per-class precision)."""

import numpy as np

from labelprop.evaluation.mapping_table2 import table2
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    metrics = [read_json(path, "map metrics", "mapping_map") for path in snakemake.input.metrics]
    confusions = {scene: np.asarray(m["confusion"]) for scene, m in zip(snakemake.params.scenes, metrics)}
    names = [c["name"] for c in snakemake.params.classes["classes"]]
    nyu_test = snakemake.input.nyu_test
    nyu = read_json(nyu_test[0], "NYU test metrics", "mapping_nyu_classifier") if nyu_test else None
    if nyu:
        ours = f"ours = NYU v2's {nyu['test_images']} test images (SVM from its {nyu['train_images']} training images)"
    else:
        ours = f"protocol {', '.join(sorted({m['protocol'] for m in metrics}))}; ours = all scenes' test pixels pooled"
    write_table(
        table2(names, confusions, None if nyu is None else np.asarray(nyu["confusion"])),
        snakemake.output[0],
        snakemake.output[1],
        title="Table 2: segment classifier, class precision TP / (TP + FP + FN) in % (paper 2)",
        notes=f"Probabilistic SVM on independent per-frame segments, {ours}, ours_<scene> per mapping scene; "
        "per-pixel = pixel accuracy, per-class = mean over classes present "
        "(NaN: class in neither ground truth nor prediction). paper: NYU v2, 795 train / 654 test images.",
    )
