# mapping: segment features and probabilistic SVMs, semantic transfer, voxel maps labelled by
# majority vote (baseline) and the dense CRF (ours); paper 2's Tables 2-3 and Fig. 4.


MAPPING_CLASSIFIER = stage_params("mapping")["classifier"]
# paper 2's protocol: one SVM from NYU v2's labelled training images labels every scene
NYU_PROTOCOL = MAPPING_CLASSIFIER["protocol"] == "nyu_labelled"


def scene_classifier(sequence):
    if NYU_PROTOCOL:
        return nyu_file("classifier.pkl")
    return semantics_file(sequence, "classifier.pkl")


rule mapping_frames:
    input:
        store=lambda w: store_dir(w.sequence),
        poses=lambda w: poses_file(w.sequence),
    output:
        store=directory(mapping_store_dir("{sequence}")),
        poses=mapping_poses_file("{sequence}"),
        report=mapping_poses_file("{sequence}", "json"),
    params:
        frames=stage_params("mapping")["frames"],
        features=stage_params("mapping")["features"],
    log:
        log_file("mapping", "{sequence}-frames"),
    benchmark:
        bench_file("mapping", "{sequence}-frames")
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/mapping_frames.py"


rule mapping_frames_table:
    input:
        reports=[mapping_poses_file(s, "json") for s in MAP_SEQUENCES],
    output:
        table_files("mapping_frames"),
    log:
        log_file("mapping", "frames_table"),
    benchmark:
        bench_file("mapping", "frames_table")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/mapping_frames_table.py"


rule mapping_features:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
        segments=lambda w: segments_file(w.sequence),
    output:
        semantics_file("{sequence}", "features.npz"),
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-features"),
    benchmark:
        bench_file("mapping", "{sequence}-features")
    resources:
        mem_mb=3000,
        runtime=30,
    script:
        "../scripts/mapping_features.py"


rule mapping_room_features:
    input:
        store=lambda w: store_dir(w.sequence),
        poses=lambda w: poses_file(w.sequence, "gt"),
    output:
        semantics_file("{sequence}", "room_features.npz"),
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
        # the one classifier key feature extraction reads: the whole group would re-extract on an SVM edit
        frame_stride=MAPPING_CLASSIFIER["train_frame_stride"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-room-features"),
    benchmark:
        bench_file("mapping", "{sequence}-room-features")
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/mapping_room_features.py"


def classifier_features():
    """Every mapping scene's features, then the training rooms' (experiment.classifier_rooms)."""
    return ([semantics_file(s, "features.npz") for s in MAP_SEQUENCES]
            + [semantics_file(s, "room_features.npz") for s in ROOM_SEQUENCES])


rule mapping_classifier:
    input:
        features=classifier_features(),
    output:
        semantics_file("{sequence}", "classifier.pkl"),
    params:
        scenes=MAP_SEQUENCES + ROOM_SEQUENCES,
        classifier=stage_params("mapping")["classifier"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-classifier"),
    benchmark:
        bench_file("mapping", "{sequence}-classifier")
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/mapping_classifier.py"


rule mapping_nyu_features:
    input:
        mat=MAPPING_CLASSIFIER["nyu_labelled_mat"] or [],
        splits=MAPPING_CLASSIFIER["nyu_splits_mat"] or [],
    output:
        nyu_file("features.npz"),
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
        # the one classifier key feature extraction reads: the whole group would re-extract on an SVM edit
        image_stride=MAPPING_CLASSIFIER["nyu_image_stride"],
        classes=CFG["classes"]["mapping"],
    log:
        log_file("mapping", "nyu-features"),
    benchmark:
        bench_file("mapping", "nyu-features")
    resources:
        mem_mb=4000,
        runtime=120,
    script:
        "../scripts/mapping_nyu_features.py"


rule mapping_nyu_classifier:
    input:
        features=nyu_file("features.npz"),
    output:
        classifier=nyu_file("classifier.pkl"),
        metrics=nyu_file("test_metrics.json"),
    params:
        classifier=MAPPING_CLASSIFIER,
        classes=CFG["classes"]["mapping"],
    log:
        log_file("mapping", "nyu-classifier"),
    benchmark:
        bench_file("mapping", "nyu-classifier")
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/mapping_nyu_classifier.py"


rule mapping_map:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
        segments=lambda w: segments_file(w.sequence),
        features=lambda w: semantics_file(w.sequence, "features.npz"),
        classifier=lambda w: scene_classifier(w.sequence),
    output:
        arrays=map_file("{sequence}", "map.npz"),
        metrics=map_file("{sequence}", "metrics.json"),
        ply=map_ply(),
        baseline_ply=map_ply(baseline=True),
    params:
        mapping=stage_params("mapping"),
        n_scenes=len(MAP_SEQUENCES),
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "{sequence}-map"),
    benchmark:
        bench_file("mapping", "{sequence}-map")
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/mapping_map.py"


# paper 2's Table 1 scores the segmentations (segmentation.smk) against the ground truth
rule mapping_table1:
    input:
        metrics=[segments_file(s, "metrics", "json") for s in MAP_SEQUENCES],
    output:
        table_files("mapping_table1"),
    params:
        specs=[MAP_SPECS[s] for s in MAP_SEQUENCES],
    log:
        log_file("mapping", "mapping_table1"),
    benchmark:
        bench_file("mapping", "mapping_table1")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/mapping_table1.py"


rule mapping_table2:
    input:
        metrics=[map_file(s, "metrics.json") for s in MAP_SEQUENCES],
        nyu_test=[nyu_file("test_metrics.json")] if NYU_PROTOCOL else [],
    output:
        table_files("mapping_table2"),
    params:
        scenes=MAP_SEQUENCES,
        classes=CFG["classes"]["mapping"],
        classifier=stage_params("mapping")["classifier"],
    log:
        log_file("mapping", "mapping_table2"),
    benchmark:
        bench_file("mapping", "mapping_table2")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/mapping_table2.py"


rule mapping_table3:
    input:
        metrics=[map_file(s, "metrics.json") for s in MAP_SEQUENCES],
    output:
        table_files("mapping_table3"),
    params:
        specs=[MAP_SPECS[s] for s in MAP_SEQUENCES],
    log:
        log_file("mapping", "mapping_table3"),
    benchmark:
        bench_file("mapping", "mapping_table3")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/mapping_table3.py"


rule mapping_figure:
    input:
        store=lambda w: mapping_store_dir(w.sequence),
        poses=lambda w: mapping_poses_file(w.sequence),
        arrays=lambda w: map_file(w.sequence, "map.npz"),
    output:
        report(figure_file("mapping/{sequence}"), caption="../report/figure_mapping.rst",
               category="Paper 2: semantic mapping", subcategory="Semantic maps (Tables 2, 3)"),
    params:
        mapping=stage_params("mapping"),
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("mapping", "figure-{sequence}"),
    benchmark:
        bench_file("mapping", "figure-{sequence}")
    resources:
        mem_mb=2000,
        runtime=5,
    script:
        "../scripts/mapping_figure.py"
