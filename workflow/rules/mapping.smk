# mapping: segment features and probabilistic SVMs, semantic transfer, voxel maps labelled by
# majority vote (baseline) and the dense CRF (ours); paper 2's Tables 2-3 and Fig. 4.


def semantics_dir(sequence):
    return f"{seq_dir(sequence)}/semantics"


def map_dir(sequence):
    return f"{seq_dir(sequence)}/maps"


MAPPING_CLASSIFIER = stage_params("mapping")["classifier"]
# paper 2's protocol: one SVM from NYU v2's labelled training images labels every scene
NYU_PROTOCOL = MAPPING_CLASSIFIER["protocol"] == "nyu_labelled"
NYU_DIR = f"{RESULTS}/nyu_labelled"


def scene_classifier(sequence):
    if NYU_PROTOCOL:
        return f"{NYU_DIR}/classifier.pkl"
    return f"{semantics_dir(sequence)}/classifier.pkl"


rule mapping_frames:
    input:
        store=lambda w: store_dir(w.sequence),
        poses=lambda w: poses_file(w.sequence),
    output:
        store=directory(f"{RESULTS}/{DATASET}/{{sequence}}/mapping_frames"),
        poses=f"{RESULTS}/{DATASET}/{{sequence}}/poses/mapping.txt",
        report=f"{RESULTS}/{DATASET}/{{sequence}}/poses/mapping.json",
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
        reports=[f"{seq_dir(s)}/poses/mapping.json" for s in MAP_SEQUENCES],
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
        f"{RESULTS}/{DATASET}/{{sequence}}/semantics/features.npz",
    params:
        mapping=lambda w: {"features": stage_params("mapping")["features"]},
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
        f"{RESULTS}/{DATASET}/{{sequence}}/semantics/room_features.npz",
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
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
    return ([f"{semantics_dir(s)}/features.npz" for s in MAP_SEQUENCES]
            + [f"{semantics_dir(s)}/room_features.npz" for s in ROOM_SEQUENCES])


rule mapping_classifier:
    input:
        features=classifier_features(),
    output:
        f"{RESULTS}/{DATASET}/{{sequence}}/semantics/classifier.pkl",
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
        f"{NYU_DIR}/features.npz",
    params:
        features=stage_params("mapping")["features"],
        felzenszwalb=stage_params("segmentation")["felzenszwalb"],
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
        features=f"{NYU_DIR}/features.npz",
    output:
        classifier=f"{NYU_DIR}/classifier.pkl",
        metrics=f"{NYU_DIR}/test_metrics.json",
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
        features=lambda w: f"{semantics_dir(w.sequence)}/features.npz",
        classifier=lambda w: scene_classifier(w.sequence),
    output:
        arrays=f"{RESULTS}/{DATASET}/{{sequence}}/maps/map.npz",
        metrics=f"{RESULTS}/{DATASET}/{{sequence}}/maps/metrics.json",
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
        metrics=[f"{seq_dir(s)}/segments/metrics.json" for s in MAP_SEQUENCES],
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
        metrics=[f"{map_dir(s)}/metrics.json" for s in MAP_SEQUENCES],
        nyu_test=[f"{NYU_DIR}/test_metrics.json"] if NYU_PROTOCOL else [],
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
        metrics=[f"{map_dir(s)}/metrics.json" for s in MAP_SEQUENCES],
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
        arrays=lambda w: f"{map_dir(w.sequence)}/map.npz",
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
