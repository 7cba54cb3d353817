# calibration: is the propagated confidence a probability? Fit on the propagation keyframes
# (each propagated from the others), measured on the evaluation frames (labelprop.calibration).

from labelprop.propagation.config_groups import method_groups
from labelprop.propagation.variant import parse_variant


# Table II's methods whose held-out labels cost one frame each (labelprop.calibration.runners)
CALIBRATED_METHODS = [m for m in TABLE2_ROWS if m in (*FLOOR_METHODS, *PROJECTION_METHODS)]


def calibration_methods():
    """method -> its Table II variant and the config groups its propagation rule gets (None: a floor)."""
    methods = {}
    for method in CALIBRATED_METHODS:
        variant = TABLE2_ROWS[method]
        groups = method_groups(CFG, method, parse_variant(variant)) if method in PROJECTION_METHODS else None
        methods[method] = {"variant": variant, "groups": groups}
    return methods


# One job for every sequence: each costs a few frames per method, less than starting a job.
rule calibration_holdout:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        poses=[poses_file(s, parse_variant(TABLE2_RUNS[OURS])["poses"]) for s in PROP_SEQUENCES],
        superpixels=[superpixels_dir(s) for s in PROP_SEQUENCES],
    output:
        calibration_files()["holdout"],
    params:
        methods=calibration_methods(),
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
    log:
        log_file("calibration", "holdout"),
    benchmark:
        bench_file("calibration", "holdout")
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/calibration_holdout.py"


rule calibration_table:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        holdout=calibration_files()["holdout"],
        runs=table2_inputs([(m, TABLE2_ROWS[m]) for m in CALIBRATED_METHODS]),
    output:
        table=calibration_files()["table"],
        maps=calibration_files()["maps"],
        figure=report(calibration_files()["figure"], caption="../report/confidence_calibration.rst",
                      category="Paper 1: label propagation", subcategory="Confidence calibration"),
    params:
        methods={m: TABLE2_ROWS[m] for m in CALIBRATED_METHODS},
        sequences=PROP_SEQUENCES,
        runs=table2_params([(m, TABLE2_ROWS[m]) for m in CALIBRATED_METHODS]),
    log:
        log_file("calibration", "table"),
    benchmark:
        bench_file("calibration", "table")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/calibration_table.py"


# (the maps come with the table; a tables/*.csv target would also want a report page and a .md)


# A video's own confidence calibration (labelprop.calibration.sequence_fit): ours' labels of each
# propagation keyframe, propagated from the others, fitted and scored leave one keyframe out. What
# `labelprop run` builds beside the labels, for the review page; the tables above do not read it.
def sequence_calibration_file(sequence):
    return f"{seq_dir(sequence)}/calibration/{OURS}/{TABLE2_RUNS[OURS]}.json"


rule sequence_calibration:
    input:
        store=lambda w: store_dir(w.sequence),
        keyframes=lambda w: keyframe_record(w.sequence),
        split=lambda w: split_file(w.sequence),
        poses=lambda w: poses_file(w.sequence, parse_variant(TABLE2_RUNS[OURS])["poses"]),
        superpixels=lambda w: superpixels_dir(w.sequence, parse_variant(TABLE2_RUNS[OURS])["superpixels"]),
    output:
        sequence_calibration_file("{sequence}"),
    params:
        groups=method_groups(CFG, OURS, parse_variant(TABLE2_RUNS[OURS])),
        classes=lambda w: class_set_for(w.sequence),
        variant=TABLE2_RUNS[OURS],
    log:
        log_file("calibration", "sequence-{sequence}"),
    benchmark:
        bench_file("calibration", "sequence-{sequence}")
    # it waits for the split alone: started beside the stretches, not after them, it leaves
    # the end of a `labelprop run` to the last stretch
    priority: 5
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/sequence_calibration.py"
