"""Rule propagation_table1: paper 1's Table I (frames and keyframe split per sequence)."""

from labelprop.evaluation.table1 import keyframe_table
from labelprop.io import FrameStore
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.split import read_split

with log_to(snakemake.log[0]):
    rows = []
    for spec, store_dir, split_path in zip(snakemake.params.specs, snakemake.input.stores, snakemake.input.splits):
        store = FrameStore(store_dir)
        rows.append(
            {
                "sequence": spec["name"],
                "paper_name": spec["paper_name"] or spec["name"],
                "role": spec["role"],
                "frames": len(store.frame_ids),
                "split": read_split(split_path),
            }
        )
    table = keyframe_table(rows)
    ratio = snakemake.params.split["ratio"]
    write_table(
        table,
        snakemake.output[0],
        snakemake.output[1],
        title="Table I: sequences and keyframes (paper 1)",
        notes=f"KF-prop = ceil({ratio:g} x KF-all); the rest evaluate. extra_eval = annotated frames between the "
        "keyframes that only evaluate (Table II scores them with the held-out keyframes). paper_* columns: paper 1's "
        "SUN3D sequences.",
    )
