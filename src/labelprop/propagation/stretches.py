"""Keyframe stretches: the frames between two consecutive propagation keyframes.

Every frame takes its labels from its nearest propagation keyframe before it and after it
(labelprop.propagation.keyframes.propagation_sources), so the frames between two consecutive
keyframes depend on those two alone: a stretch is a job of its own, and a new, changed or deleted
annotation reruns only the stretches it bounds. The frames before the first keyframe and after
the last form the open stretches `start--<id>` and `<id>--end`.

`gather_stretches` writes the stretches' outputs as one propagation folder, the same files as a
single job over the whole sequence writes (labelprop.io.propagated), so no consumer can tell.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path

from labelprop.errors import InputError
from labelprop.io.artifacts import read_json
from labelprop.io.atomic import atomic_directory
from labelprop.io.links import link_or_copy

START, END = "start", "end"
SEPARATOR = "--"
FRAME_FOLDERS = ("labels", "confidence", "evidence")  # the per-frame images of a propagation folder


@dataclass(frozen=True)
class Stretch:
    """The frames strictly between `before` and `after` (None: the sequence's start or end)."""

    before: str | None
    after: str | None

    @property
    def name(self) -> str:
        return f"{self.before or START}{SEPARATOR}{self.after or END}"

    @property
    def bounds(self) -> list[str]:
        """The keyframes its frames propagate from."""
        return [k for k in (self.before, self.after) if k is not None]

    @classmethod
    def parse(cls, name: str) -> "Stretch":
        before, sep, after = name.partition(SEPARATOR)
        if not sep or not before or not after or SEPARATOR in after:
            raise ValueError(f"a stretch is named <keyframe>{SEPARATOR}<keyframe>, found {name!r}")
        return cls(None if before == START else before, None if after == END else after)


def keyframe_stretches(frame_ids: list[str], propagate: list[str]) -> list[Stretch]:
    """The stretches of a sequence's propagation keyframes that hold at least one frame, in order."""
    position = {f: i for i, f in enumerate(frame_ids)}
    for keyframe in propagate:
        if keyframe not in position:
            raise ValueError(f"propagation keyframe {keyframe} is not a frame of the sequence")
        if SEPARATOR in keyframe or keyframe in (START, END):
            raise ValueError(
                f"frame id {keyframe!r} cannot name a stretch (it holds {SEPARATOR!r} or is {START}/{END})"
            )
    ordered = sorted(set(propagate), key=position.__getitem__)
    if not ordered:
        return []
    bounds = [None, *ordered, None]
    found = []
    for before, after in zip(bounds, bounds[1:]):
        first = 0 if before is None else position[before] + 1
        last = len(frame_ids) if after is None else position[after]
        if first < last:
            found.append(Stretch(before, after))
    return found


def stretch_frames(frame_ids: list[str], stretch: Stretch) -> list[str]:
    """The frames of `stretch`, in sequence order."""
    position = {f: i for i, f in enumerate(frame_ids)}
    for keyframe in stretch.bounds:
        if keyframe not in position:
            raise ValueError(f"stretch {stretch.name}: keyframe {keyframe} is not a frame of the sequence")
    first = 0 if stretch.before is None else position[stretch.before] + 1
    last = len(frame_ids) if stretch.after is None else position[stretch.after]
    return frame_ids[first:last]


def gather_stretches(stretch_dirs, out_dir, frame_ids: list[str], propagate: list[str]) -> dict:
    """One propagation folder from the stretches' folders (each written by PropagationWriter):
    their frame images linked (copied where links fail), one manifest with the frames in sequence
    order and the whole split's propagation keyframes. Returns the manifest's frames."""
    manifests = [
        (Path(d), read_json(Path(d) / "manifest.json", "stretch manifest", "propagate_stretch")) for d in stretch_dirs
    ]
    info, frames, origin = None, {}, {}
    for folder, manifest in manifests:
        shared = {k: v for k, v in manifest.items() if k not in ("frames", "propagation_keyframes")}
        if info is None:
            info = manifest
        elif shared != {k: v for k, v in info.items() if k not in ("frames", "propagation_keyframes")}:
            raise InputError(folder / "manifest.json", "stretches of one run differ in method, variant or settings")
        for frame_id, details in manifest["frames"].items():
            if frame_id in frames:
                raise InputError(folder / "manifest.json", f"frame {frame_id} is in two stretches")
            frames[frame_id], origin[frame_id] = details, folder
    if info is None:
        raise ValueError("gather_stretches needs at least one stretch")
    order = {f: i for i, f in enumerate(frame_ids)}
    unknown = [f for f in frames if f not in order]
    if unknown:
        raise InputError(origin[unknown[0]], f"frame {unknown[0]} is not a frame of the sequence")
    ordered = {f: frames[f] for f in sorted(frames, key=order.__getitem__)}
    manifest = {k: (list(propagate) if k == "propagation_keyframes" else v) for k, v in info.items() if k != "frames"}
    with atomic_directory(out_dir) as tmp:
        for sub in FRAME_FOLDERS:
            present = [f for f in ordered if (origin[f] / sub / f"{f}.png").is_file()]
            if sub in ("labels", "confidence") or present:
                (tmp / sub).mkdir()
            for frame_id in present:
                link_or_copy(origin[frame_id] / sub / f"{frame_id}.png", tmp / sub / f"{frame_id}.png")
        (tmp / "manifest.json").write_text(json.dumps({**manifest, "frames": ordered}, indent=1) + "\n")
    return ordered


def remove_stale_stretches(folder, kept) -> list[str]:
    """Remove the stretch folders under `folder` that are not in `kept` (stretches an edit of the
    keyframes replaced); their names."""
    folder, names = Path(folder), {Path(k).name for k in kept}
    stale = (
        sorted(p.name for p in folder.iterdir() if p.is_dir() and SEPARATOR in p.name and p.name not in names)
        if folder.is_dir()
        else []
    )
    for name in stale:
        shutil.rmtree(folder / name)
    return stale


def planned_stretches(store_root, ratio: float, seed: int, keyframes: list[str] | None = None):
    """(stretches, evaluation keyframes) of a store's split as the split rule will write it, worked
    out while the workflow plans its jobs; `keyframes`: the annotated frames as they will be (a
    dry run's, before the import), else the store's."""
    from labelprop.io import FrameStore
    from labelprop.split import split_keyframes

    store = FrameStore(store_root)
    annotated = store.keyframes if keyframes is None else [f for f in store.frame_ids if f in set(keyframes)]
    held_out = [f for f in store.meta.evaluation_only if f in set(annotated)]
    split = split_keyframes(annotated, ratio, seed, store.name, held_out)
    return keyframe_stretches(store.frame_ids, split["propagate"]), split["evaluate"]
