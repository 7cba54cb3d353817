# propagation: labels of every non-propagation frame, per sequence, under
# propagated/<method>/<variant>/ (variant = swept values, labelprop.propagation.variant).

# Table II's runs and rows (TABLE2_RUNS, TABLE2_ROWS) come from labelprop.propagation.table2_runs,
# through common.smk; a new method joins them there.

from functools import lru_cache

from labelprop.io import FrameStore
from labelprop.propagation.config_groups import method_groups
from labelprop.propagation.propagate import EVERY_KEYFRAME
from labelprop.propagation.stretches import Stretch, planned_stretches, stretch_frames
from labelprop.propagation.variant import parse_optical_flow_variant, parse_variant, read_float, split_ratio_suffix

wildcard_constraints:
    projection_method="|".join(PROJECTION_METHODS),
    stretch="[^/]+",
    floor_method="|".join(FLOOR_METHODS),


def projection_groups(w):
    """The config groups the method reads, whole (labelprop.propagation.config_groups.GROUPS_READ),
    with the potts weight and occlusion test its variant names."""
    return method_groups(CFG, w.projection_method, parse_variant(w.variant))


def labelled_every(w):
    """Every projection method labels the frames Table II scores; ours (OURS) also every
    frame_every-th frame, which SegNet's Prop sets train on and the sweeps score."""
    return stage_params("propagation")["frame_every" if w.projection_method == OURS else "score_every"]


def projection_superpixels(w):
    method = parse_variant(w.variant)["superpixels"]
    return [] if method == "none" else superpixels_dir(w.sequence, method)


# Where the keyframes are known while the jobs are planned (a `labelprop` project's keyframe
# record), each stretch between consecutive propagation keyframes is a job of its own
# (propagation.stretch_jobs): an annotation reruns the stretches it bounds, and propagate_projection
# gathers them into the same folder one job over the sequence writes.
@lru_cache(maxsize=None)
def stretch_plan(sequence, method, variant):
    """(stretches, evaluation keyframes) of the sequence's split, or None: one job for the sequence
    (also for projection_every_keyframe, whose frames read keyframes beyond their stretch)."""
    if not CFG["propagation"]["stretch_jobs"] or not keyframe_record(sequence) or method == EVERY_KEYFRAME:
        return None
    ratio = split_ratio_suffix(variant)[1]
    ratio = read_float(SPLIT_RATIO) if ratio is None else ratio
    return planned_stretches(store_dir(sequence), ratio, CFG["split"]["seed"], PLANNED_KEYFRAMES)


def stretch_dir(sequence, method, variant, stretch):
    return f"{seq_dir(sequence)}/propagated_stretches/{method}/{variant}/{stretch}"


def planned_stretch_dirs(w):
    plan = stretch_plan(w.sequence, w.projection_method, w.variant)
    if plan is None:
        return []
    return [stretch_dir(w.sequence, w.projection_method, w.variant, s.name) for s in plan[0]]


def stretch_keyframe_labels(w):
    """The label maps of the stretch's two keyframes, the only labels its frames read: a new or
    changed annotation elsewhere leaves the stretch as it is. A dry run's planned keyframes may
    have none yet (their stretches are new, so pending anyway)."""
    paths = [f"{store_dir(w.sequence)}/labels/{k}.png" for k in Stretch.parse(w.stretch).bounds]
    return paths if PLANNED_KEYFRAMES is None else [p for p in paths if os.path.isfile(p)]


def stretch_evaluation_frames(w):
    """The evaluation keyframes inside the stretch (labelled like every scored frame)."""
    plan = stretch_plan(w.sequence, w.projection_method, w.variant)
    if plan is None:
        return []
    inside = set(stretch_frames(FrameStore(store_dir(w.sequence)).frame_ids, Stretch.parse(w.stretch)))
    return [f for f in plan[1] if f in inside]


rule propagate_projection:
    input:
        store=lambda w: store_dir(w.sequence),
        keyframes=lambda w: keyframe_record(w.sequence),
        split=lambda w: variant_split_file(w.sequence, w.variant),  # -kf<ratio> variants: that split
        poses=lambda w: poses_file(w.sequence, parse_variant(w.variant)["poses"]),
        superpixels=projection_superpixels,
        stretches=planned_stretch_dirs,  # planned in stretches: they are gathered
    output:
        directory(propagated_dir("{sequence}", "{projection_method}", "{variant}")),
    params:
        groups=projection_groups,
        label_every=labelled_every,
        classes=lambda w: class_set_for(w.sequence),
        stretch_folder=lambda w: stretch_dir(w.sequence, w.projection_method, w.variant, ""),
    log:
        log_file("propagation", "{sequence}-{projection_method}-{variant}"),
    benchmark:
        bench_file("propagation", "{sequence}-{projection_method}-{variant}")
    resources:
        mem_mb=3000,
        runtime=60,
    script:
        "../scripts/propagate_projection.py"


rule propagate_stretch:
    input:
        store=lambda w: store_dir(w.sequence),
        labels=stretch_keyframe_labels,
        poses=lambda w: poses_file(w.sequence, parse_variant(w.variant)["poses"]),
        superpixels=projection_superpixels,
    output:
        directory(stretch_dir("{sequence}", "{projection_method}", "{variant}", "{stretch}")),
    params:
        groups=projection_groups,
        label_every=labelled_every,
        classes=lambda w: class_set_for(w.sequence),
        evaluate=stretch_evaluation_frames,
    log:
        log_file("propagation", "{sequence}-{projection_method}-{variant}-{stretch}"),
    benchmark:
        bench_file("propagation", "{sequence}-{projection_method}-{variant}-{stretch}")
    resources:
        mem_mb=3000,
        runtime=60,
    script:
        "../scripts/propagate_stretch.py"


# Table II's floors: a frame copies one propagation keyframe's annotation (labelprop.propagation.floors).
rule propagate_floor:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: variant_split_file(w.sequence, w.variant),
    output:
        directory(propagated_dir("{sequence}", "{floor_method}", "{variant}")),
    params:
        score_every=stage_params("propagation")["score_every"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("propagation", "{sequence}-{floor_method}-{variant}"),
    benchmark:
        bench_file("propagation", "{sequence}-{floor_method}-{variant}")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/propagate_floor.py"


# Table II's ceiling: every superpixel takes its majority true class (labelprop.propagation.oracle).
rule propagate_superpixel_oracle:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: split_file(w.sequence),
        superpixels=lambda w: superpixels_dir(w.sequence, w.superpixels),
    output:
        directory(propagated_dir("{sequence}", "superpixel_oracle", "sp_{superpixels}")),
    params:
        score_every=stage_params("propagation")["score_every"],
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("propagation", "{sequence}-superpixel_oracle-{superpixels}"),
    benchmark:
        bench_file("propagation", "{sequence}-superpixel_oracle-{superpixels}")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/propagate_oracle.py"


# Optical-flow baseline (paper 1, IV-A): labels pass frame to frame along the flow k -> k-1.
def optical_flow_groups(w):
    """The crf and optical_flow groups, whole, with the flow and potts weight its variant names."""
    return method_groups(CFG, "optical_flow", parse_optical_flow_variant(w.variant))


rule propagate_optical_flow:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: variant_split_file(w.sequence, w.variant),
        superpixels=lambda w: superpixels_dir(w.sequence, parse_optical_flow_variant(w.variant)["superpixels"]),
    output:
        directory(propagated_dir("{sequence}", "optical_flow", "{variant}")),
    params:
        groups=optical_flow_groups,
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("propagation", "{sequence}-optical_flow-{variant}"),
    benchmark:
        bench_file("propagation", "{sequence}-optical_flow-{variant}")
    resources:
        mem_mb=2000,
        runtime=60,
    script:
        "../scripts/propagate_optical_flow.py"


rule figure_propagation:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: split_file(w.sequence),
        runs=lambda w: [propagated_dir(w.sequence, m, v) for m, v in TABLE2_RUNS.items()],
    output:
        report(propagation_figure_file(), caption="../report/figure_propagation.rst",
               category="Paper 1: label propagation", subcategory="Propagation accuracy (Table II)"),
    params:
        methods=lambda w: list(TABLE2_RUNS),
        classes=lambda w: class_set_for(w.sequence),
        frames=lambda w: stage_params("report")["figure_frames"],
    log:
        log_file("report", "propagation-{sequence}"),
    benchmark:
        bench_file("report", "propagation-{sequence}")
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/figure_propagation.py"


# Paper 1, Fig. 5: the event (an instance leaves the view and returns) is chosen over all sequences.
rule figure_fig5:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        flow=[propagated_dir(s, "optical_flow", TABLE2_RUNS["optical_flow"]) for s in PROP_SEQUENCES],
        ours=[ours_dir(s) for s in PROP_SEQUENCES],
    output:
        report(fig5_file(), caption="../report/figure_fig5.rst",
               category="Paper 1: label propagation", subcategory="Propagation accuracy (Table II)"),
    params:
        sequences=PROP_SEQUENCES,
        classes=CFG["classes"]["propagation"],
    log:
        log_file("report", "propagation_fig5"),
    benchmark:
        bench_file("report", "propagation_fig5")
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figure_fig5.py"
