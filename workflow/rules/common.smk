# What the experiment runs and where every artifact lives, derived from the composed config CFG.
# Every global and helper that more than one file reads is defined here, and each artifact's file
# name is spelled once, in a helper that rule outputs call with wildcards ("{sequence}") and
# all_targets() (at the end: what `snakemake all` builds) with values. The Snakefile includes this
# file first; the rule files may come in any order (tests/test_workflow_includes.py).

import os

from labelprop.config.command_line import planned_keyframes
from labelprop.config.segnet import ScheduleConfig, StoppingConfig
from labelprop.config.structured import structured
from labelprop.labelme.annotation_folder import KEYFRAME_RECORD
from labelprop.mapping.cells import cell_name
from labelprop.nets.planned import planned_runs
from labelprop.propagation.table2_runs import FLOOR_METHODS, OURS, PROJECTION_METHODS, default_runs
from labelprop.propagation.variant import spell_float
from labelprop.studies.robustness import METHODS as ROBUSTNESS_METHODS, robustness_points
from labelprop.studies.sweeps import PARAMETERS as SWEEP_PARAMETERS

RESULTS = CFG["results"]
DATASET = CFG["dataset"]["name"]
EXPERIMENT = CFG["experiment"]
ALL_PROP_SPECS = {s["name"]: s for s in EXPERIMENT["propagation_sequences"]}
# Propagation, its tables and SegNet need annotated keyframes; unlabelled sequences (7-Scenes,
# TUM) still get ingest, poses, superpixels and figures.
PROP_SPECS = {n: s for n, s in ALL_PROP_SPECS.items() if s["labelled"]}
MAP_SPECS = {s["name"]: s for s in EXPERIMENT["mapping_sequences"]}
ROOM_SPECS = {s["name"]: s for s in EXPERIMENT["classifier_rooms"]}  # only train paper 2's classifier
SPECS = {**ALL_PROP_SPECS, **MAP_SPECS, **ROOM_SPECS}
PROP_SEQUENCES = list(PROP_SPECS)
MAP_SEQUENCES = list(MAP_SPECS)
ROOM_SEQUENCES = list(ROOM_SPECS)
SEQUENCES = [s for s in SPECS if s not in ROOM_SPECS]
SPLIT_RATIO = spell_float(CFG["split"]["ratio"])  # as -kf<ratio> names it
DATASET_ROOT = CFG["dataset"].get("root")  # where a real dataset's sequences are, or are downloaded to
POSES_TABLE_METHODS = list(CFG["poses"]["table_methods"])  # tables/poses.*: these against ground truth
# `labelprop run -n` plans the stretches of the keyframes its import would leave (propagation.smk)
PLANNED_KEYFRAMES = planned_keyframes(config)

# Table II (labelprop.propagation.table2_runs): method -> variant of the runs that sweeps vary and
# the figures draw, and of its rows in reading order; robustness, calibration, SegNet's Prop sets
# and the review pages start from these variants. OURS names "the" propagated labels (ours_dir).
TABLE2_RUNS, TABLE2_ROWS = default_runs(CFG)
SWEEPS = EXPERIMENT["sweeps"]
SWEPT = [p for p in SWEEP_PARAMETERS if SWEEPS.get(p)]  # tables/sweep_<parameter>.* in `all`
ROBUSTNESS_POINTS = robustness_points(
    {m: TABLE2_ROWS[m] for m in ROBUSTNESS_METHODS}, EXPERIMENT["robustness"], CFG["split"]["ratio"]
)
REALISM_SEQUENCES = list(ALL_PROP_SPECS)  # the sensor-realism table: every sequence rendered

# SegNet (paper 1, Table III): sequences 1-4 train, 5-8 test, any of role validation decide when
# a model trained to convergence (segnet.stopping) stops; the schedule's cells (schedule, set,
# iterations, seed) and the models they need, (set, iterations, seed), each trained once. A model's
# seed and iterations are in its path and training reads the network, training and compute
# groups, so editing the schedule, the sets, the evaluation or the figure retrains no model
# already trained.
SEGNET_TRAIN = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "train"]
SEGNET_TEST = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]
SEGNET_VALIDATION = [s for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "validation"]
SEGNET_SCHEDULE = structured(ScheduleConfig, CFG["segnet"]["schedule"], "segnet.schedule")
SEGNET_STOPPING = structured(StoppingConfig, CFG["segnet"]["stopping"], "segnet.stopping")
TRAINSET_NAMES = list(SEGNET_SCHEDULE.trainsets)
SEGNET_SEEDS = list(dict.fromkeys(int(s) for s in SEGNET_SCHEDULE.seeds))
SEGNET_RUNS = planned_runs(SEGNET_SCHEDULE, SEGNET_STOPPING)

# Paper 2: under its NYU protocol one SVM from NYU v2's labelled training images labels every
# scene. The ablation of Table 3 runs when the experiment asks for it and has scenes.
NYU_PROTOCOL = CFG["mapping"]["classifier"]["protocol"] == "nyu_labelled"
MAPPING_ABLATION = bool(EXPERIMENT.get("mapping_ablation")) and bool(MAP_SEQUENCES)

wildcard_constraints:
    sequence="[^/]+",
    dataset="[^/]+",


# --- config and paths ---------------------------------------------------------------------------


def stage_params(name):
    """A stage's config as a plain dict: the params rerun trigger sees every edit."""
    return CFG[name]


def class_set_for(sequence):
    """Paper 1 sequences use the propagation class set, paper 2 scenes the mapping one."""
    return CFG["classes"]["propagation" if sequence in ALL_PROP_SPECS else "mapping"]


def store_dir(sequence):
    return f"{RESULTS}/data/{DATASET}/{sequence}"


# Synthetic scenes are rendered by one rule and annotated by another (data.smk).
RENDERED = DATASET == "synthetic"


def rendered_frames_dir(sequence):
    return f"{RESULTS}/data/{DATASET}-frames/{sequence}"


def frames_dir(sequence):
    """What the stages that read no label take (superpixels, poses): a rendered scene's frames
    before annotation, so an edit of dataset.annotation reruns none of them; else the store."""
    return rendered_frames_dir(sequence) if RENDERED else store_dir(sequence)


def seq_dir(sequence):
    return f"{RESULTS}/{DATASET}/{sequence}"


def keyframe_record(sequence):
    """Input of the jobs that read labels, where `labelprop run` keeps one for the sequence (its
    keyframe ids and label digests, labelprop.labelme.annotation_folder): importing annotations
    rewrites it and not the frame store's time, so they rerun and superpixels and poses do not."""
    path = f"{seq_dir(sequence)}/{KEYFRAME_RECORD}"
    return path if os.path.isfile(path) else []


def split_file(sequence, ratio=None):
    """The keyframe split of a ratio (a number, or the "{ratio}" wildcard; None: split.ratio's)."""
    ratio = SPLIT_RATIO if ratio is None else ratio if isinstance(ratio, str) else spell_float(ratio)
    return f"{seq_dir(sequence)}/split/{ratio}.json"


def variant_split_file(sequence, variant):
    """The keyframe split a propagation variant uses: its -kf<ratio> suffix, else split.ratio's."""
    from labelprop.propagation.variant import split_ratio_suffix

    return split_file(sequence, split_ratio_suffix(variant)[1])


def poses_file(sequence, method=None, ext="txt"):
    """A trajectory (.txt, TUM format) or its estimation status (.json); error.json: trajectory errors."""
    return f"{seq_dir(sequence)}/poses/{method or CFG['poses']['method']}.{ext}"


def mapping_store_dir(sequence):
    """The frames paper 2 maps (labelprop.mapping.frames): a frame store of the kept frames."""
    return f"{seq_dir(sequence)}/mapping_frames"


def mapping_poses_file(sequence, ext="txt"):
    """Their poses in the world frame paper 2 works in (mapping.frames.gravity); .json: the report."""
    return poses_file(sequence, "mapping", ext)


def poses_error_file(sequence="{sequence}"):
    """The trajectory errors of poses.table_methods against ground truth."""
    return poses_file(sequence, "error", "json")


def download_dir(sequence="{sequence}"):
    """A public sequence fetched into dataset.root (SUN3D's place__scan folders)."""
    return f"{DATASET_ROOT}/{sequence}"


def source_input(sequence):
    """Input of ingest for real datasets that can be downloaded (else nothing): a missing public
    sequence is fetched first (download.smk)."""
    if DATASET not in ("sun3d", "nyu") or not DATASET_ROOT:
        return []
    if DATASET == "nyu":
        mat = CFG["dataset"].get("nyu_labeled_mat")
        return [mat] if mat else []
    from pathlib import Path as _Path

    nested = _Path(DATASET_ROOT) / sequence.replace("__", "/")
    return [] if nested.exists() else [download_dir(sequence)]


def log_file(stage, name):
    return f"{RESULTS}/logs/{stage}/{name}.log"


def bench_file(stage, name):
    return f"{RESULTS}/benchmarks/{stage}/{name}.tsv"


def table_file(stem, ext="csv"):
    return f"{RESULTS}/tables/{stem}.{ext}"


def table_files(stem):
    return [table_file(stem, "csv"), table_file(stem, "md")]


def figure_file(name):
    """A figure under results/figures/ (`name` may hold a folder: mapping/{sequence})."""
    return f"{RESULTS}/figures/{name}.png"


def viewer_page(sequence="{sequence}"):
    return f"{RESULTS}/viewer/{sequence}/index.html"


def report_table_page(stem="{stem}"):
    """A table's HTML page for Snakemake's report, which shows HTML but only links CSV."""
    return f"{RESULTS}/report/tables/{stem}.html"


def summary_file():
    return f"{RESULTS}/summary.md"


def speed_files():
    """Where the run's time went (rule speed_table): table, one-sentence summary, report page."""
    return {
        "csv": f"{RESULTS}/benchmarks/speed.csv",
        "md": f"{RESULTS}/benchmarks/speed.md",
        "sentence": f"{RESULTS}/benchmarks/speed_summary.md",
        "html": f"{RESULTS}/report/speed.html",
    }


def superpixels_dir(sequence, method=None):
    return f"{seq_dir(sequence)}/superpixels/{method or CFG['superpixels']['method']}"


def propagated_dir(sequence, method, variant):
    return f"{seq_dir(sequence)}/propagated/{method}/{variant}"


def ours_dir(sequence):
    """The propagated labels every consumer takes as "the" labels: ours (OURS), default variant."""
    return propagated_dir(sequence, OURS, TABLE2_RUNS[OURS])


def segments_file(sequence, method=None, ext="npz"):
    """Segment-id maps of a sequence (labelprop.segmentation.segment_files format); .json: a summary or scores."""
    return f"{seq_dir(sequence)}/segments/{method or CFG['segmentation']['method']}.{ext}"


def semantics_file(sequence, name):
    """Paper 2's segment features and classifier of a scene (or classifier room)."""
    return f"{seq_dir(sequence)}/semantics/{name}"


def map_file(sequence, name):
    """A scene's voxel map, its metrics and the ablation's evidence and cells (maps/ablation/...)."""
    return f"{seq_dir(sequence)}/maps/{name}"


def nyu_file(name):
    """Paper 2's NYU-labelled protocol: one classifier for every scene."""
    return f"{RESULTS}/nyu_labelled/{name}"


def budget_points_file(sequence, strategy):
    return f"{seq_dir(sequence)}/annotation_budget/{strategy}.json"


def clean_dir(sequence):
    """The sequence rendered in the clean world, for the sensor-realism table."""
    return f"{RESULTS}/realism/synthetic_clean/{sequence}"


def segnet_run_files(trainset="{trainset}", iterations="{iterations}", seed="{seed}"):
    """One trained model (a training set, its length in iterations and a seed): its weights,
    losses, test predictions and scores."""
    run = f"{RESULTS}/segnet/{trainset}/it{iterations}/seed{seed}"
    return {
        "model": f"{run}/model.pt",
        "losses": f"{run}/losses.csv",
        "predictions": f"{run}/predictions",
        "scores": f"{run}/scores.json",
    }


def segnet_checkpoint_dir(trainset, iterations, seed):
    return f"{RESULTS}/segnet/checkpoints/{trainset}-it{iterations}-seed{seed}"


def segnet_trainsets_file():
    return f"{RESULTS}/segnet/trainsets.json"


# --- each stage's artifacts: poses, propagation and paper 1's tables and figures ---


def trajectory_figure_file(sequence="{sequence}"):
    return figure_file(f"trajectories/{sequence}")


def poses_table_files():
    return table_files("poses")


def frames_figure_file(sequence="{sequence}"):
    return figure_file(f"frames/{sequence}")


def propagation_figure_file(sequence="{sequence}"):
    """Paper 1's Fig. 4 for a test sequence: RGB, ground truth, each run of TABLE2_RUNS."""
    return figure_file(f"propagation/{sequence}")


def fig5_file():
    return figure_file("propagation_fig5")


def table1_files():
    return table_files("propagation_table1")


def table2_files():
    """Table II: the table, its paired differences, where the error is, and its reading."""
    return {
        "table": table_files("propagation_table2"),
        "differences": table_file("propagation_table2_differences", "csv"),
        "errors": table_files("propagation_table2_errors"),
        "reading": table_file("propagation_table2_reading", "md"),
    }


def coverage_files():
    """Coverage of the evidence masks and accuracy kept against filled (rule propagation_coverage)."""
    return table_files("propagation_coverage")


def propagation_sweep_files():
    return table_files("propagation_sweep")


def table2_inputs(runs):
    """Every propagation sequence's output of each (method, variant) run a table scores."""
    return [propagated_dir(s, m, v) for m, v in runs for s in PROP_SEQUENCES]


def table2_params(runs):
    return [{"method": m, "variant": v, "sequence": s} for m, v in runs for s in PROP_SEQUENCES]


def table3_files():
    """Table III: the table, every run's scores, the claims' tests and their reading."""
    return {
        "table": table_files("propagation_table3"),
        "runs": table_file("propagation_table3_runs", "csv"),
        "tests": table_file("propagation_table3_tests", "csv"),
        "reading": table_file("propagation_table3_reading", "md"),
    }


def segnet_figure_file():
    """Paper 1's Fig. 6: SegNet's predictions on the test sequences."""
    return figure_file("segnet_fig6")


def sweep_files(parameter="{parameter}"):
    """A sweep of one parameter (experiment.sweeps): its table and figure."""
    csv, md = table_files(f"sweep_{parameter}")
    return {"csv": csv, "md": md, "figure": figure_file(f"sweeps/{parameter}")}


def robustness_files():
    csv, md = table_files("robustness")
    return {"csv": csv, "md": md, "figure": figure_file("robustness")}


def realism_files():
    csv, md = table_files("sensor_realism")
    return {"csv": csv, "md": md}


def calibration_files():
    """The calibration's held-out confidences, its table, reliability maps and figure."""
    return {
        "holdout": f"{RESULTS}/{DATASET}/calibration/holdout.json",
        "table": table_files("confidence_calibration"),
        "maps": table_file("confidence_calibration_maps", "csv"),
        "figure": figure_file("confidence_calibration"),
    }


def budget_files():
    return {"table": table_files("annotation_budget"), "figure": figure_file("annotation_budget")}


# --- paper 2's artifacts: segments, features, classifiers, maps, the ablation ---


def segmentation_metrics_file(sequence="{sequence}"):
    """Table 1's scores of every segmentation of a scene."""
    return segments_file(sequence, "metrics", "json")


def segmentation_levels_file(sequence="{sequence}"):
    """The scores of every StreamGBH level (the level curve)."""
    return segments_file(sequence, "levels", "json")


def segmentation_figure_file(sequence="{sequence}"):
    return figure_file(f"segmentation/{sequence}")


def level_curve_files():
    """Table 1 over every StreamGBH level (experiment.level_curve) and its figure."""
    csv, md = table_files("segmentation_level_curve")
    return {"csv": csv, "md": md, "figure": figure_file("segmentation/level_curve")}


def features_file(sequence="{sequence}", segmentation=None):
    """A scene's segment features; with `segmentation`, those of that segmentation's segments."""
    return semantics_file(sequence, "features.npz" if segmentation is None else f"features-{segmentation}.npz")


def room_features_file(sequence="{sequence}"):
    """A classifier room's features (experiment.classifier_rooms): they only train the classifier."""
    return semantics_file(sequence, "room_features.npz")


def classifier_file(sequence="{sequence}"):
    return semantics_file(sequence, "classifier.pkl")


def nyu_files():
    """Paper 2's NYU-labelled protocol: the training images' features, the one classifier for
    every scene, and its scores on NYU's test images."""
    return {
        "features": nyu_file("features.npz"),
        "classifier": nyu_file("classifier.pkl"),
        "test_metrics": nyu_file("test_metrics.json"),
    }


def scene_classifier(sequence):
    """The classifier that scores a scene's segments: the NYU-trained one under that protocol."""
    return nyu_files()["classifier"] if NYU_PROTOCOL else classifier_file(sequence)


def map_files(sequence="{sequence}"):
    """A scene's voxel map (arrays), its metrics, and the labelled map and its majority-vote
    baseline as PLY files."""
    return {
        "arrays": map_file(sequence, "map.npz"),
        "metrics": map_file(sequence, "metrics.json"),
        "ply": f"{RESULTS}/maps/{sequence}.ply",
        "baseline_ply": f"{RESULTS}/maps/{sequence}-baseline.ply",
    }


def map_figure_file(sequence="{sequence}"):
    return figure_file(f"mapping/{sequence}")


def mapping_tables():
    """Paper 2's Tables 1-3 and the table of the frames it maps."""
    return {
        "table1": table_files("mapping_table1"),
        "table2": table_files("mapping_table2"),
        "table3": table_files("mapping_table3"),
        "frames": table_files("mapping_frames"),
    }


def ablation_fused_file(sequence="{sequence}"):
    """The mapping ablation's fused voxel evidence of a scene, shared by every cell."""
    return map_file(sequence, "ablation/fused.npz")


def ablation_evidence_file(sequence="{sequence}", segments="{segments}", scores="{scores}"):
    return map_file(sequence, f"ablation/evidence-{segments}-{scores}.npz")


def ablation_cell_file(sequence="{sequence}", segments="{segments}", scores="{scores}", fusion="{fusion}"):
    """One cell of the ablation's grid (labelprop.mapping.ablation.cells) on a scene."""
    return map_file(sequence, f"ablation/{cell_name(segments, scores, fusion)}.json")


def ablation_table_files():
    """The ablation's table (csv, md), its tests and its reading, in the order its script writes."""
    csv, md = table_files("mapping_table3_ablation")
    return {
        "csv": csv,
        "md": md,
        "tests": table_file("mapping_table3_ablation_tests", "csv"),
        "reading": table_file("mapping_table3_ablation_reading", "md"),
    }


# --- what `all` builds --------------------------------------------------------------------------
# Functions, called when Snakemake builds the DAG.


def stage_targets():
    """The tables, figures, maps and pages of every stage the experiment runs."""
    if EXPERIMENT["table3_only"]:
        return table3_targets()
    targets = []
    if CFG["poses"]["table"] and POSES_TABLE_METHODS:
        targets += poses_table_files() + [trajectory_figure_file(s) for s in SEQUENCES]
    targets += [ours_dir(s) for s in PROP_SEQUENCES]
    targets += [propagated_dir(s, "optical_flow", TABLE2_RUNS["optical_flow"]) for s in PROP_SEQUENCES]
    targets += [propagation_figure_file(s) for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]
    if PROP_SEQUENCES:
        targets += [fig5_file()]
        targets += table1_files()
        table2 = table2_files()
        targets += table2["table"] + table2["errors"] + coverage_files()
    targets += table3_targets()
    mapping = mapping_tables()
    if MAP_SEQUENCES:
        targets += mapping["table2"] + mapping["table3"] + mapping["frames"]
    targets += [map_files(s)["ply"] for s in MAP_SEQUENCES]
    targets += [map_figure_file(s) for s in MAP_SEQUENCES]
    if MAP_SEQUENCES:
        targets += mapping["table1"]
        if CFG["experiment"]["level_curve"]:
            targets += list(level_curve_files().values())
    targets += [segmentation_figure_file(s) for s in MAP_SEQUENCES]
    if MAPPING_ABLATION:
        ablation = ablation_table_files()
        targets += [ablation["csv"], ablation["md"], ablation["reading"]]  # the tests CSV comes with them, without a report page
    targets += [f for sweep in map(sweep_files, SWEPT) for f in (sweep["csv"], sweep["figure"])]
    if ROBUSTNESS_POINTS and PROP_SEQUENCES:
        targets += list(robustness_files().values())
    if DATASET == "synthetic" and REALISM_SEQUENCES:  # a mapping-only experiment has no sequences to compare
        targets += list(realism_files().values())
    if PROP_SEQUENCES:
        calibration = calibration_files()
        targets += calibration["table"] + [calibration["figure"]]
    if EXPERIMENT["name"] == "annotation_budget" and PROP_SEQUENCES:
        budget = budget_files()
        targets += budget["table"] + [budget["figure"]]
    targets += [frames_figure_file(s) for s in SEQUENCES]
    targets += [viewer_page(s) for s in PROP_SEQUENCES]
    return targets


def table3_targets():
    """Table III and its figure, where the experiment has SegNet's sequences and models."""
    if SEGNET_TRAIN and SEGNET_TEST and TRAINSET_NAMES and SEGNET_SEEDS:
        return table3_files()["table"] + [segnet_figure_file()]
    return []


def table_stems(targets):
    """Stems of the tables among `targets` (results/tables/<stem>.csv)."""
    prefix = table_file("", "csv").removesuffix(".csv")
    return sorted({t[len(prefix) : -len(".csv")] for t in targets if t.startswith(prefix) and t.endswith(".csv")})


def report_targets():
    """Every stage target and an HTML page of each of their tables."""
    targets = stage_targets()
    return targets + [report_table_page(stem) for stem in table_stems(targets)]


def all_targets():
    """Everything `snakemake all` builds: the stages' artifacts, their report pages, the summary
    page, and last the speed table, which reads the benchmark files of all the others."""
    return report_targets() + [summary_file()] + list(speed_files().values())
