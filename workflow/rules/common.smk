# Path helpers only: every artifact's location, derived from the composed config CFG.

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

ALL_TARGETS = []  # each stage file appends the artifacts `all` must build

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
    return f"{seq_dir(sequence)}/split/{SPLIT_RATIO if ratio is None else format(ratio, 'g')}.json"


def variant_split_file(sequence, variant):
    """The keyframe split a propagation variant uses: its -kf<ratio> suffix, else split.ratio's."""
    from labelprop.propagation.variant import split_keyframe_ratio

    return split_file(sequence, split_keyframe_ratio(variant)[1])


def poses_file(sequence, method=None):
    return f"{seq_dir(sequence)}/poses/{method or CFG['poses']['method']}.txt"


def mapping_store_dir(sequence):
    """The frames paper 2 maps (labelprop.mapping.frames): a frame store of the kept frames."""
    return f"{seq_dir(sequence)}/mapping_frames"


def mapping_poses_file(sequence):
    """Their poses in the world frame paper 2 works in (mapping.frames.gravity)."""
    return f"{seq_dir(sequence)}/poses/mapping.txt"


def log_file(stage, name):
    return f"{RESULTS}/logs/{stage}/{name}.log"


def bench_file(stage, name):
    return f"{RESULTS}/benchmarks/{stage}/{name}.tsv"


def table_files(stem):
    return [f"{RESULTS}/tables/{stem}.csv", f"{RESULTS}/tables/{stem}.md"]


def superpixels_dir(sequence, method=None):
    return f"{seq_dir(sequence)}/superpixels/{method or CFG['superpixels']['method']}"


def propagated_dir(sequence, method, variant):
    return f"{seq_dir(sequence)}/propagated/{method}/{variant}"


def segments_file(sequence, method=None):
    """Segment-id maps of a sequence (labelprop.segmentation.store format)."""
    return f"{seq_dir(sequence)}/segments/{method or CFG['segmentation']['method']}.npz"
