"""Which annotated keyframes each unlabelled frame takes its labels from (paper 1, III-B)."""

from __future__ import annotations

import bisect

from labelprop.errors import InputError


def propagation_sources(frame_ids: list[str], propagate: list[str], where=None) -> dict[str, list[str]]:
    """Every frame that is not a propagation keyframe -> its nearest propagation keyframes.

    A frame k between keyframes l < k < n gets [l, n]; before the first or after the last
    keyframe it gets the one it has. Evaluation keyframes are targets like any other frame.
    """
    order = {f: i for i, f in enumerate(frame_ids)}
    unknown = [k for k in propagate if k not in order]
    if unknown:
        raise InputError(
            where, f"propagation keyframe {unknown[0]} is not a frame of the sequence; regenerate the split"
        )
    if not propagate:
        first = next(iter(frame_ids), "?")
        raise InputError(
            where,
            f"no propagation keyframe: frame {first} (and every other) has no labelled keyframe to propagate from; "
            "the split needs at least one",
        )
    positions = sorted(order[k] for k in propagate)
    keyset = set(propagate)
    sources = {}
    for frame_id in frame_ids:
        if frame_id in keyset:
            continue
        i = order[frame_id]
        at = bisect.bisect_left(positions, i)
        chosen = []
        if at > 0:
            chosen.append(frame_ids[positions[at - 1]])
        if at < len(positions):
            chosen.append(frame_ids[positions[at]])
        sources[frame_id] = chosen
    return sources


def scored_frames(frame_ids: list[str], propagate: list[str], evaluate: list[str], every: int) -> list[str]:
    """The frames projection labels and Table II's dense protocol scores: every `every`-th frame
    of the sequence (by position) and every evaluation keyframe, never a propagation keyframe.

    The CRF is the cost of a propagated frame; frames a few hundredths of a second apart add
    little to a mean, so the paper's own sampling for Prop-large (every 5th frame) is enough.
    """
    if every < 1:
        raise ValueError(f"propagation.frame_every must be >= 1, found {every}")
    keep, wanted = set(propagate), set(evaluate)
    return [f for i, f in enumerate(frame_ids) if f not in keep and (i % every == 0 or f in wanted)]
