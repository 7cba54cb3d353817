"""Paper 1, Fig. 5: an object leaves the view and comes back; optical flow loses its label, projection does not.

The segment is chosen from the synthetic ground-truth instances (`find_reappearance`): an
instance visible in frame a, gone for a run of frames, and visible again in frame b. Real data
has no instance ids: the strip then shows `pick_event`'s evenly spaced frames, nothing outlined.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from labelprop.classes import ClassSet
from labelprop.figures.common import image_grid
from labelprop.io import FrameStore


@dataclass
class Reappearance:
    sequence: str
    instance: int
    frames: list[str]  # shown: last visible, absent ones, reappearance, a later frame
    left: str  # last frame with the instance before it leaves
    back: str  # first frame it is visible again
    score: tuple


def instance_areas(store: FrameStore) -> tuple[np.ndarray, np.ndarray]:
    """(instance ids, (n_instances, n_frames) visible pixel counts) over the whole sequence."""
    per_frame = [np.bincount(store.instances(f).ravel()) for f in store.frame_ids]
    n = max(len(c) for c in per_frame)
    areas = np.stack([np.pad(c, (0, n - len(c))) for c in per_frame], axis=1)
    ids = np.flatnonzero(areas.sum(axis=1) > 0)
    return ids[ids > 0], areas[ids[ids > 0]]


def find_reappearance(
    store: FrameStore, propagate: list[str], min_fraction: float = 0.01, dip: float = 0.1
) -> Reappearance | None:
    """The best leave-and-return event of one sequence (see module docstring), or None.

    An absence is a run of frames where the instance has no pixel (or, failing any, less than
    `dip` of its peak area), framed by frames a (before) and b (after) where it covers at least
    `min_fraction` of the image. b is the first such propagated frame, and the event ranks first when the
    keyframe that starts b's flow chain does not see the instance's class at all (then no flow
    chain can bring that label back, while projection uses the nearest keyframes on both sides),
    next when that keyframe does not see the instance itself.
    """
    frames = store.frame_ids
    keys = sorted(frames.index(k) for k in propagate)
    min_area = min_fraction * store.size[0] * store.size[1]
    best = None
    ids, areas = instance_areas(store)
    for instance, area in zip(ids, areas):
        visible = np.flatnonzero(area >= min_area)
        for full, gone in ((1, area == 0), (0, area < dip * area.max())):
            step = np.diff(np.r_[0, gone.astype(np.int8), 0])
            for g0, g1 in zip(np.flatnonzero(step == 1), np.flatnonzero(step == -1) - 1):  # gone runs [g0, g1]
                before = visible[visible < g0]
                after = [i for i in visible[visible > g1] if frames[i] not in propagate]
                if not len(before) or not after:
                    continue
                a, b = int(before[-1]), int(after[0])
                chain = [k for k in keys if k <= b]
                source = chain[-1] if chain else keys[0]
                cls = (
                    np.bincount(store.gt(frames[b])[store.instances(frames[b]) == instance]).argmax()
                    if store.meta.has_gt
                    else -1
                )
                class_unseen = cls > 0 and not np.any(store.label(frames[source]) == cls)
                score = (class_unseen, bool(area[source] < min_area), full, g1 - g0 + 1, int(area[b]))
                if best is None or score > best.score:
                    stop = next((k for k in keys if k > b), len(frames))
                    shown = [a, (g0 + g1) // 2, b, (b + stop - 1 + 1) // 2]
                    shown = [frames[i] for i in dict.fromkeys(shown) if frames[i] not in propagate or i == a]
                    best = Reappearance(store.name, int(instance), shown, frames[a], frames[b], score)
            if best is not None and best.instance == instance:
                break  # a full disappearance of this instance: no need for its dips
    return best


def snap_to_labelled(event: Reappearance, frame_ids: list[str], labelled: set[str]) -> Reappearance:
    """The event with every shown frame moved to the nearest frame every run labelled
    (ours labels every propagation.frame_every-th frame), order kept, duplicates dropped."""
    if not labelled:
        return event
    positions = sorted(frame_ids.index(f) for f in labelled)

    def nearest(frame_id: str) -> str:
        if frame_id in labelled:
            return frame_id
        i = frame_ids.index(frame_id)
        return frame_ids[min(positions, key=lambda p: (abs(p - i), p))]

    shown = list(dict.fromkeys(nearest(f) for f in event.frames))
    return Reappearance(event.sequence, event.instance, shown, nearest(event.left), nearest(event.back), event.score)


def instance_accuracy(store: FrameStore, instance: int, frame_id: str, labels: np.ndarray) -> float:
    """Fraction of the instance's pixels whose label equals the dense ground truth (NaN without
    instance ids or dense ground truth: real data has neither)."""
    if not (store.meta.has_instances and store.meta.has_gt):
        return float("nan")
    mask = store.instances(frame_id) == instance
    return float(np.mean(labels[mask] == store.gt(frame_id)[mask])) if mask.any() else float("nan")


def fig5_strip(store: FrameStore, classes: ClassSet, event: Reappearance, runs: dict, path) -> dict:
    """Rows RGB (the instance outlined) / one per run; columns the event's frames. Returns the
    per-frame accuracy of each run on the instance's pixels (NaN where it is out of view)."""
    import cv2

    rgb_row = []
    for frame_id in event.frames:
        rgb = store.color(frame_id).copy()
        if store.meta.has_instances:  # else pick_event's fallback: instance 0, nothing to outline
            mask = (store.instances(frame_id) == event.instance).astype(np.uint8)
            contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
            cv2.drawContours(rgb, contours, -1, (255, 255, 0), max(1, store.size[0] // 160))
        rgb_row.append(rgb)
    rows, accuracy = [rgb_row], {}
    for name, run in runs.items():
        available = set(run.frames)
        row = []
        for frame_id in event.frames:
            labels = run.labels(frame_id) if frame_id in available else store.label(frame_id)
            row.append(classes.colorize(labels))
            accuracy.setdefault(name, {})[frame_id] = round(
                instance_accuracy(store, event.instance, frame_id, labels), 3
            )
        rows.append(row)
    titles = [f"{f}{' (left)' if f == event.left else ''}{' (back)' if f == event.back else ''}" for f in event.frames]
    row_labels = ["RGB"] + [f"{name}" for name in runs]
    image_grid(rows, titles, row_labels, path)
    return accuracy


def pick_event(stores: dict[str, FrameStore], splits: dict[str, dict]) -> Reappearance:
    """The best event over the sequences; without any (short runs), 4 evenly spaced propagated
    frames of the longest sequence with instance 0 (nothing outlined) so the strip still shows both methods."""
    events = [
        e
        for name, store in stores.items()
        if store.meta.has_instances
        for e in [find_reappearance(store, splits[name]["propagate"])]
        if e is not None
    ]
    if events:
        return max(events, key=lambda e: e.score)
    name = max(stores, key=lambda n: len(stores[n].frame_ids))
    propagated = [f for f in stores[name].frame_ids if f not in splits[name]["propagate"]]
    shown = [propagated[i] for i in dict.fromkeys(np.linspace(0, len(propagated) - 1, 4).round().astype(int))]
    return Reappearance(name, 0, shown, shown[0], shown[-1], ())
