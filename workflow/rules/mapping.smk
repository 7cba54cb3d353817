# mapping: segment features and probabilistic SVMs, semantic transfer, voxel maps labelled by
# majority vote (baseline) and the dense CRF (ours); paper 2's Tables 2-3 and Fig. 4.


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
        mapping_tables()["frames"],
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
        features_file(),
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
        room_features_file(),
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
        # the one classifier key feature extraction reads: the whole group would re-extract on an SVM edit
        frame_stride=stage_params("mapping")["classifier"]["train_frame_stride"],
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
    return [features_file(s) for s in MAP_SEQUENCES] + [room_features_file(s) for s in ROOM_SEQUENCES]


rule mapping_classifier:
    input:
        features=classifier_features(),
    output:
        classifier_file(),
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
        mat=stage_params("mapping")["classifier"]["nyu_labelled_mat"] or [],
        splits=stage_params("mapping")["classifier"]["nyu_splits_mat"] or [],
    output:
        nyu_files()["features"],
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
        # the one classifier key feature extraction reads: the whole group would re-extract on an SVM edit
        image_stride=stage_params("mapping")["classifier"]["nyu_image_stride"],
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
        features=nyu_files()["features"],
    output:
        classifier=nyu_files()["classifier"],
        metrics=nyu_files()["test_metrics"],
    params:
        classifier=stage_params("mapping")["classifier"],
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
        features=lambda w: features_file(w.sequence),
        classifier=lambda w: scene_classifier(w.sequence),
    output:
        **map_files(),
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
        metrics=[segmentation_metrics_file(s) for s in MAP_SEQUENCES],
    output:
        mapping_tables()["table1"],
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
        metrics=[map_files(s)["metrics"] for s in MAP_SEQUENCES],
        nyu_test=[nyu_files()["test_metrics"]] if NYU_PROTOCOL else [],
    output:
        mapping_tables()["table2"],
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
        metrics=[map_files(s)["metrics"] for s in MAP_SEQUENCES],
    output:
        mapping_tables()["table3"],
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
        arrays=lambda w: map_files(w.sequence)["arrays"],
    output:
        report(map_figure_file(), caption="../report/figure_mapping.rst",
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
