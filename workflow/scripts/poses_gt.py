"""Rule poses_gt: the frame store's ground-truth trajectory as the poses stage output."""

from labelprop.io import FrameStore, write_tum_poses
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    store = FrameStore(snakemake.input.store)
    poses = store.poses_gt()
    write_tum_poses(snakemake.output[0], store.meta.timestamps, [poses[f] for f in store.frame_ids])
