"""Rules table2 / propagation_sweep: paper 1's Table II from propagated labels, both protocols."""


from labelprop.classes import ClassSet
from labelprop.evaluation.table2 import evaluate_run, propagation_table
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation import PropagatedLabels
from labelprop.tables import write_table
from labelprop.split import read_split

NOTES = """protocol keyframes = the paper's (evaluation keyframes against their annotations); dense = every
propagation.frame_every-th frame and every evaluation keyframe, the same frames for every method, against the
dense ground truth (synthetic data). Class 0 (unknown) is ignored in the
ground truth; means average over the classes present. paper_* = paper 1's Table II mean row (SUN3D).
Variant: poses_<trajectory>-sp_<superpixels>-potts<b>-occ_<depth|zbuffer|none>; optical_flow (paper 1's OF
baseline): flow_<dis|farneback>-sp_<superpixels>-potts<b>."""

POSES = {
    "gt": "the frame store's ground-truth trajectory (for synthetic data: the renderer's exact poses)",
    "odometry": "visual odometry estimated from the frames themselves (paper 2, section 3.1), as a user without "
                "ground truth gets them",
    "rgbd_odometry": "Open3D's RGB-D odometry estimated from the frames themselves",
}

with log_to(snakemake.log[0]):
    classes = ClassSet.from_dict(snakemake.params.classes)
    stores = {s: FrameStore(p) for s, p in zip(snakemake.params.sequences, snakemake.input.stores)}
    splits = {s: read_split(p) for s, p in zip(snakemake.params.sequences, snakemake.input.splits)}
    records = []
    for run, path in zip(snakemake.params.runs, snakemake.input.runs):
        store = stores[run["sequence"]]
        confusions = evaluate_run(store, PropagatedLabels(path, store.size), splits[run["sequence"]], len(classes),
                                  snakemake.params.frame_every)
        for protocol, confusion in confusions.items():
            records.append({**run, "protocol": protocol, "confusion": confusion})
    table = propagation_table(records, classes.names)
    poses = snakemake.params.get("poses")
    notes = NOTES if poses is None else NOTES + f"\nPoses used to propagate: {poses} = {POSES.get(poses, poses)}."
    write_table(table, snakemake.output[0], snakemake.output[1], title=snakemake.params.title, notes=notes)
