# Every artifact's location, derived from the composed config CFG: each path pattern is spelled
# once here, and rule outputs call the same helpers with wildcards ("{sequence}"). At the end,
# all_targets(): what `snakemake all` builds.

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
SPLIT_RATIO = f"{CFG['split']['ratio']:g}"

wildcard_constraints:
    sequence="[^/]+",
    dataset="[^/]+",


def stage_params(name):
    """A stage's config as a plain dict: the params rerun trigger sees every edit."""
    return CFG[name]


def class_set_for(sequence):
    """Paper 1 sequences use the propagation class set, paper 2 scenes the mapping one."""
    return CFG["classes"]["propagation" if sequence in ALL_PROP_SPECS else "mapping"]


def store_dir(sequence):
    return f"{RESULTS}/data/{DATASET}/{sequence}"


def seq_dir(sequence):
    return f"{RESULTS}/{DATASET}/{sequence}"


def split_file(sequence, ratio=None):
    """The keyframe split of a ratio (a number, or the "{ratio}" wildcard; None: split.ratio's)."""
    ratio = SPLIT_RATIO if ratio is None else ratio if isinstance(ratio, str) else format(ratio, "g")
    return f"{seq_dir(sequence)}/split/{ratio}.json"


def variant_split_file(sequence, variant):
    """The keyframe split a propagation variant uses: its -kf<ratio> suffix, else split.ratio's."""
    from labelprop.propagation.variant import split_keyframe_ratio

    return split_file(sequence, split_keyframe_ratio(variant)[1])


def poses_file(sequence, method=None, ext="txt"):
    """A trajectory (.txt, TUM format) or its estimation status (.json); error.json: trajectory errors."""
    return f"{seq_dir(sequence)}/poses/{method or CFG['poses']['method']}.{ext}"


def mapping_store_dir(sequence):
    """The frames paper 2 maps (labelprop.mapping.frames): a frame store of the kept frames."""
    return f"{seq_dir(sequence)}/mapping_frames"


def mapping_poses_file(sequence, ext="txt"):
    """Their poses in the world frame paper 2 works in (mapping.frames.gravity); .json: the report."""
    return poses_file(sequence, "mapping", ext)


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


def map_ply(sequence="{sequence}", baseline=False):
    """Paper 2's labelled voxel map of a scene (its majority-vote baseline with baseline=True)."""
    return f"{RESULTS}/maps/{sequence}{'-baseline' if baseline else ''}.ply"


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


def calibration_holdout_file():
    return f"{RESULTS}/{DATASET}/calibration/holdout.json"


def clean_dir(sequence):
    """The sequence rendered in the clean world, for the sensor-realism table."""
    return f"{RESULTS}/realism/synthetic_clean/{sequence}"


def segnet_run_dir(trainset, iterations, seed):
    """One trained model: a training set, its length in iterations and a seed."""
    return f"{RESULTS}/segnet/{trainset}/it{iterations}/seed{seed}"


def segnet_checkpoint_dir(trainset, iterations, seed):
    return f"{RESULTS}/segnet/checkpoints/{trainset}-it{iterations}-seed{seed}"


def segnet_trainsets_file():
    return f"{RESULTS}/segnet/trainsets.json"


# --- what `all` builds --------------------------------------------------------------------------
# Functions, called when Snakemake builds the DAG (every rule file is read by then), so no rule
# file depends on being included after another.


def stage_targets():
    """The tables, figures, maps and pages of every stage the experiment runs."""
    targets = []
    if CFG["poses"]["table"] and POSES_TABLE_METHODS:
        targets += table_files("poses") + [trajectory_figure(s) for s in SEQUENCES]
    targets += [propagated_dir(s, "projection", TABLE2_RUNS["projection"]) for s in PROP_SEQUENCES]
    targets += [propagated_dir(s, "optical_flow", TABLE2_RUNS["optical_flow"]) for s in PROP_SEQUENCES]
    targets += [figure_file(f"propagation/{s}") for s in PROP_SEQUENCES if PROP_SPECS[s]["role"] == "test"]
    if PROP_SEQUENCES:
        targets += [figure_file("propagation_fig5")]
        targets += table_files("propagation_table1")
        targets += table_files("propagation_table2") + table_files("propagation_table2_errors")
    if SEGNET_TRAIN and SEGNET_TEST and TRAINSET_NAMES and SEGNET_SEEDS:
        targets += table_files("propagation_table3") + [SEGNET_FIGURE]
    if MAP_SEQUENCES:
        targets += table_files("mapping_table2") + table_files("mapping_table3") + table_files("mapping_frames")
    targets += [map_ply(s) for s in MAP_SEQUENCES]
    targets += [figure_file(f"mapping/{s}") for s in MAP_SEQUENCES]
    if MAP_SEQUENCES:
        targets += table_files("mapping_table1")
        if CFG["experiment"]["level_curve"]:
            targets += table_files("segmentation_level_curve") + [LEVEL_CURVE_FIGURE]
    targets += [figure_file(f"segmentation/{s}") for s in MAP_SEQUENCES]
    if MAPPING_ABLATION:
        targets += ABLATION_TABLE + ABLATION_EXTRA[1:]  # the tests CSV comes with them, without a report page
    targets += [f for p in SWEPT for f in [table_file(f"sweep_{p}"), figure_file(f"sweeps/{p}")]]
    if ROBUSTNESS_POINTS and PROP_SEQUENCES:
        targets += table_files("robustness") + [figure_file("robustness")]
    if DATASET == "synthetic" and REALISM_SEQUENCES:  # a mapping-only experiment has no sequences to compare
        targets += table_files("sensor_realism")
    if PROP_SEQUENCES:
        targets += table_files("confidence_calibration") + [figure_file("confidence_calibration")]
    if EXPERIMENT["name"] == "annotation_budget" and PROP_SEQUENCES:
        targets += table_files("annotation_budget") + [figure_file("annotation_budget")]
    targets += [figure_file(f"frames/{s}") for s in SEQUENCES]
    targets += [viewer_page(s) for s in PROP_SEQUENCES]
    return targets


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
