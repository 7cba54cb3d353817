"""What a projection job reads, as the workflow's rules hand it over: shared by the job over a
whole sequence and the job over one keyframe stretch (labelprop.propagation.stretches).

A variant naming pose noise or a depth shift (robustness curves) propagates from perturbed poses
and depth maps (labelprop.propagation.perturb); an unperturbed variant reads them as they are."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from labelprop.classes import ClassSet
from labelprop.io import FrameStore
from labelprop.io.superpixel_files import read_superpixels
from labelprop.propagation.config_groups import PropagationSettings
from labelprop.propagation.frame_poses import poses_by_frame
from labelprop.propagation.perturb import misregistered, perturb_poses
from labelprop.propagation.propagate import propagate_projection
from labelprop.propagation.variant import parse_variant

log = logging.getLogger("labelprop")


@dataclass
class ProjectionJob:
    store: FrameStore
    poses: dict
    superpixels: object
    settings: PropagationSettings
    classes: ClassSet
    method: str
    info: dict
    poses_path: str

    @classmethod
    def read(cls, store_dir, poses_path, superpixels_dir, method: str, variant: str, groups: dict, classes: dict):
        fields = parse_variant(variant)
        store = misregistered(FrameStore(store_dir), fields["shift_px"])
        classes = ClassSet.from_dict(classes)
        superpixels = read_superpixels(superpixels_dir, store.size) if superpixels_dir else None
        poses = perturb_poses(
            poses_by_frame(poses_path, store), fields["translation_cm"], fields["rotation_deg"], store.name
        )
        info = {"method": method, "variant": variant, "classes": classes.name}
        perturbation = {k: fields[k] for k in ("translation_cm", "rotation_deg", "shift_px") if k in fields}
        if perturbation:  # unperturbed runs keep the manifest they always had
            info["perturbation"] = perturbation
            log.info("%s %s: perturbed %s", store.name, variant, perturbation)
        settings = PropagationSettings.from_groups(groups)
        return cls(store, poses, superpixels, settings, classes, method, info, str(poses_path))

    @classmethod
    def of_rule(cls, inputs, wildcards, params) -> "ProjectionJob":
        """From a rule's named inputs (store, poses, superpixels), wildcards (projection_method,
        variant) and params (groups, classes), as propagate_projection and propagate_stretch name them."""
        return cls.read(
            inputs.store,
            inputs.poses,
            inputs.superpixels,
            wildcards.projection_method,
            wildcards.variant,
            params.groups,
            params.classes,
        )

    def propagate(self, propagate: list[str], targets: list[str], out_dir) -> dict:
        """Label `targets` from the `propagate` keyframes into `out_dir`; the manifest's frames."""
        return propagate_projection(
            self.store,
            propagate,
            self.poses,
            self.superpixels,
            self.settings,
            self.classes.palette,
            out_dir,
            poses_path=self.poses_path,
            info=self.info,
            targets=targets,
            method=self.method,
        )
