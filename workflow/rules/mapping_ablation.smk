# mapping ablation: paper 2's Table 3 taken apart (labelprop.mapping.ablation): segments x
# scores x fusion, each cell its own cached job on one scene's cached voxel evidence. In `all`
# when experiment.mapping_ablation is true (experiment=mapping_ablation, which reuses the default
# run's cache; the target `mapping_ablation` builds it alone). A job's params hold only the groups it
# reads, so changing one (the CRF's weights, transfer's c) reruns only the cells that use it; the
# fusion and the evidence read single top-level or crf keys, which no group of their own holds yet.

from labelprop.mapping.cells import FUSIONS, SCORES, SEGMENTS, cell_name, cells


def evidence_inputs(w):
    """The segment maps and features of the asked segmentation (the independent segments live in
    features.npz itself); the classifier only when it scores them."""
    inputs = {"fused": ablation_fused_file(w.sequence), "features": features_file(w.sequence)}
    if w.segments != "independent":
        inputs["segments"] = segments_file(w.sequence, w.segments)
    if w.segments == "consistent_nocarry":
        inputs["table"] = features_file(w.sequence, w.segments)
    if w.scores != "oracle":
        inputs["classifier"] = scene_classifier(w.sequence)
    return inputs


CELL_WILDCARDS = {"segments": "|".join(SEGMENTS), "scores": "|".join(SCORES), "fusion": "|".join(FUSIONS)}


rule mapping_features_segmentation:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
        segments=lambda w: segments_file(w.sequence, w.segmentation),
        features=lambda w: features_file(w.sequence),
    output:
        features_file("{sequence}", "{segmentation}"),
    wildcard_constraints:
        segmentation="consistent_nocarry",
    params:
        features=stage_params("mapping")["features"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-features-{segmentation}"),
    benchmark:
        bench_file("mapping", "{sequence}-features-{segmentation}")
    resources:
        mem_mb=3000,
        runtime=30,
    script:
        "../scripts/mapping_features_segmentation.py"


rule mapping_fused:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
    output:
        ablation_fused_file(),
    params:
        voxel_size=stage_params("mapping")["voxel_size"],
        pixel_stride=stage_params("mapping")["pixel_stride"],
        features=stage_params("mapping")["features"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-fused"),
    benchmark:
        bench_file("mapping", "{sequence}-fused")
    resources:
        mem_mb=3000,
        runtime=20,
    script:
        "../scripts/mapping_fused.py"


rule mapping_evidence:
    input:
        unpack(evidence_inputs),
    output:
        ablation_evidence_file(),
    wildcard_constraints:
        segments=CELL_WILDCARDS["segments"],
        scores=CELL_WILDCARDS["scores"],
    params:
        # the logs' floor alone: the rest of mapping.crf is the cells' (mapping_cell)
        probability_floor=stage_params("mapping")["crf"]["probability_floor"],
        transfer=lambda w: stage_params("mapping")["transfer"] if w.scores == "transferred" else {},
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-evidence-{segments}-{scores}"),
    benchmark:
        bench_file("mapping", "{sequence}-evidence-{segments}-{scores}")
    resources:
        mem_mb=3000,
        runtime=20,
    script:
        "../scripts/mapping_evidence.py"


rule mapping_cell:
    input:
        lambda w: ablation_evidence_file(w.sequence, w.segments, w.scores),
    output:
        ablation_cell_file(),
    wildcard_constraints:
        **CELL_WILDCARDS,
    params:
        crf=lambda w: stage_params("mapping")["crf"] if w.fusion != "vote" else {},
    log:
        log_file("mapping", "{sequence}-cell-{segments}-{scores}-{fusion}"),
    benchmark:
        bench_file("mapping", "{sequence}-cell-{segments}-{scores}-{fusion}")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/mapping_cell.py"


rule mapping_table3_ablation:
    input:
        cells=[ablation_cell_file(s, *c) for s in MAP_SEQUENCES for c in cells()],
    output:
        list(ablation_table_files().values()),
    params:
        scenes=MAP_SEQUENCES,
        cells=[cell_name(*c) for c in cells()],
    log:
        log_file("mapping", "table3_ablation"),
    benchmark:
        bench_file("mapping", "table3_ablation")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/mapping_table3_ablation.py"


rule mapping_ablation:
    """The ablation alone: snakemake -j2 mapping_ablation --config 'overrides=["experiment=mapping_ablation"]'."""
    input:
        list(ablation_table_files().values()),
        # and Table 1 over StreamGBH's levels when the experiment turns it on (segmentation.smk)
        list(level_curve_files().values()) if CFG["experiment"]["level_curve"] else [],
