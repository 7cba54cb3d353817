"""Rule propagate_projection: one projection method (labelprop.propagation.propagate) of one sequence, one variant.

A variant naming pose noise or a depth shift (robustness curves) propagates from perturbed poses
and depth maps (labelprop.propagation.perturb); an unperturbed variant reads them as they are."""

import cv2

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.logs import log_to
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.frame_poses import poses_by_frame
from labelprop.propagation.keyframes import scored_frames
from labelprop.propagation.perturb import misregistered, perturb_poses
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.variant import parse_variant
from labelprop.split import read_split
from labelprop.superpixels.superpixel_files import read_superpixels

cv2.setNumThreads(1)
with log_to(snakemake.log[0]) as log:
    variant = snakemake.wildcards.variant
    fields = parse_variant(variant)
    store = misregistered(FrameStore(snakemake.input.store), fields["shift_px"])
    split = read_split(snakemake.input.split)
    classes = ClassSet.from_dict(snakemake.params.classes)
    method = snakemake.wildcards.projection_method
    targets = scored_frames(store.frame_ids, split["propagate"], split["evaluate"], snakemake.params.label_every)
    superpixels = read_superpixels(snakemake.input.superpixels, store.size) if snakemake.input.superpixels else None
    poses = perturb_poses(
        poses_by_frame(snakemake.input.poses, store), fields["translation_cm"], fields["rotation_deg"], store.name
    )
    info = {"method": method, "variant": variant, "classes": classes.name}
    perturbation = {k: fields[k] for k in ("translation_cm", "rotation_deg", "shift_px") if k in fields}
    if perturbation:  # unperturbed runs keep the manifest they always had
        info["perturbation"] = perturbation
        log.info("%s %s: perturbed %s", store.name, variant, perturbation)
    propagate_projection(
        store,
        split["propagate"],
        poses,
        superpixels,
        PropagationSettings.from_groups(snakemake.params.groups),
        classes.palette,
        snakemake.output[0],
        poses_path=snakemake.input.poses,
        info=info,
        targets=targets,
        method=method,
    )
