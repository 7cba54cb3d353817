# propagation: labels of every non-propagation frame, per sequence, under
# propagated/<method>/<variant>/ (variant = swept values, labelprop.propagation.variant).

from labelprop.propagation.variant import optical_flow_variant, parse_optical_flow_variant, parse_variant, projection_variant


def default_projection_variant():
    p = stage_params("propagation")
    return projection_variant(CFG["poses"]["method"], CFG["superpixels"]["method"], p["potts"], p["occlusion"])


# Runs that Table II compares: method -> variant. Other propagation methods add their entry.
TABLE2_RUNS = {"projection": default_projection_variant()}


def sweep_projection_variants():
    sweep = stage_params("propagation")["sweep"]
    return [projection_variant(CFG["poses"]["method"], sp, potts, occ)
            for sp in sweep["superpixels"] for occ in sweep["occlusion"] for potts in sweep["potts"]]


def projection_params(w):
    swept = parse_variant(w.variant)
    # neither the OF knobs nor the sweep lists (which only name other variants) rerun projection
    shared = {k: v for k, v in stage_params("propagation").items() if k not in ("optical_flow", "sweep")}
    return {**shared, "potts": swept["potts"], "occlusion": swept["occlusion"]}


rule propagate_projection:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: variant_split_file(w.sequence, w.variant),  # -kf<ratio> variants: that split
        poses=lambda w: poses_file(w.sequence, parse_variant(w.variant)["poses"]),
        superpixels=lambda w: superpixels_dir(w.sequence, parse_variant(w.variant)["superpixels"]),
    output:
        directory(f"{RESULTS}/{DATASET}/{{sequence}}/propagated/projection/{{variant}}"),
    params:
        propagation=projection_params,
        classes=lambda w: class_set_for(w.sequence),
    log:
        log_file("propagation", "{sequence}-projection-{variant}"),
    benchmark:
        bench_file("propagation", "{sequence}-projection-{variant}")
    resources:
        mem_mb=3000,
        runtime=60,
    script:
        "../scripts/propagate_projection.py"


ALL_TARGETS += [propagated_dir(s, "projection", TABLE2_RUNS["projection"]) for s in PROP_SEQUENCES]


# Optical-flow baseline (paper 1, IV-A): labels pass frame to frame along the flow k -> k-1.
def default_optical_flow_variant():
    p = stage_params("propagation")
    return optical_flow_variant(p["optical_flow"]["flow"], CFG["superpixels"]["method"], p["potts"])


TABLE2_RUNS["optical_flow"] = default_optical_flow_variant()


# The CRF settings optical flow shares with projection (labelprop.propagation.decode).
OPTICAL_FLOW_SHARED_KEYS = ("no_evidence", "band_px", "max_cycles")


def optical_flow_params(w):
    swept = parse_optical_flow_variant(w.variant)
    p = stage_params("propagation")
    shared = {k: p[k] for k in OPTICAL_FLOW_SHARED_KEYS}  # projection-only knobs do not rerun OF
    return {**shared, "potts": swept["potts"], "optical_flow": {**p["optical_flow"], "flow": swept["flow"]}}


rule propagate_optical_flow:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: variant_split_file(w.sequence, w.variant),
        superpixels=lambda w: superpixels_dir(w.sequence, parse_optical_flow_variant(w.variant)["superpixels"]),
    output:
        directory(f"{RESULTS}/{DATASET}/{{sequence}}/propagated/optical_flow/{{variant}}"),
    params:
        propagation=optical_flow_params,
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


ALL_TARGETS += [propagated_dir(s, "optical_flow", TABLE2_RUNS["optical_flow"]) for s in PROP_SEQUENCES]


rule figure_propagation:
    input:
        store=lambda w: store_dir(w.sequence),
        split=lambda w: split_file(w.sequence),
        runs=lambda w: [propagated_dir(w.sequence, m, v) for m, v in TABLE2_RUNS.items()],
    output:
        report(f"{RESULTS}/figures/propagation/{{sequence}}.png", caption="../report/figure_propagation.rst",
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


ALL_TARGETS += [f"{RESULTS}/figures/propagation/{s}.png" for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]


# Paper 1, Fig. 5: the event (an instance leaves the view and returns) is chosen over all sequences.
rule figure_fig5:
    input:
        stores=[store_dir(s) for s in PROP_SEQUENCES],
        splits=[split_file(s) for s in PROP_SEQUENCES],
        flow=[propagated_dir(s, "optical_flow", TABLE2_RUNS["optical_flow"]) for s in PROP_SEQUENCES],
        projection=[propagated_dir(s, "projection", TABLE2_RUNS["projection"]) for s in PROP_SEQUENCES],
    output:
        report(f"{RESULTS}/figures/propagation_fig5.png", caption="../report/figure_fig5.rst",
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


ALL_TARGETS += [f"{RESULTS}/figures/propagation_fig5.png"] if PROP_SEQUENCES else []
