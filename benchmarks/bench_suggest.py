"""Next-frame selection (`labelprop suggest`) on the 1,000 real 7-Scenes redkitchen frames on one
core (CPU seconds of this one-threaded process, robust to a busy machine): seconds per frame of
the video, split into reading the frames' 3D footprints and the greedy choice, and peak memory.

Writes benchmarks/out/suggest.json. Its "comparisons" set the whole selection against uniform
spacing (the papers' keyframes: picking them costs next to nothing) and against reading the
sampled depth maps alone (what any 3D-aware choice pays at least), with the issue's target of
at most 2 s for 1,000 frames. Usage: bench_suggest.py [budget]  (default 10 frames to suggest).
"""

import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.datasets.sevenscenes import read_pose  # noqa: E402
from labelprop.geometry import Intrinsics  # noqa: E402
from labelprop.io import FrameStore, SequenceMeta, write_tum_poses  # noqa: E402
from labelprop.shared_data import REDKITCHEN, find_shared_data  # noqa: E402
from labelprop.suggest.footprints import footprints, sampled_frames  # noqa: E402
from labelprop.suggest.greedy import greedy_picks  # noqa: E402
from labelprop.suggest.select import suggest_frames  # noqa: E402

BUDGET = int(sys.argv[1]) if len(sys.argv) > 1 else 10
N_FRAMES = 1000
TARGET_S = 2.0  # the target: at most 2 s of one core for 1,000 frames


def kitchen_store(redkitchen: Path, root: Path) -> FrameStore:
    """A store over the 1,000 real frames whose depth/ links to the originals (suggest reads depth and poses only)."""
    (root / "depth").mkdir(parents=True)
    ids = [f"{n:06d}" for n in range(N_FRAMES)]
    for frame_id in ids:
        (root / "depth" / f"{frame_id}.png").symlink_to(redkitchen / f"frame-{frame_id}.depth.png")
    times = [n / 30 for n in range(N_FRAMES)]
    write_tum_poses(root / "poses_gt.txt", times, [read_pose(redkitchen / f"frame-{i}.pose.txt") for i in ids])
    meta = SequenceMeta(
        "redkitchen",
        "sevenscenes",
        Intrinsics(640, 480, 585.0, 585.0, 320.0, 240.0),
        "paper1",
        ids,
        times,
        has_poses=True,
        color_format="jpg",
    )
    (root / "sequence.json").write_text(meta.to_json())
    return FrameStore(root)


def cpu(call):
    start = time.process_time()
    result = call()
    return result, time.process_time() - start


def main():
    pipeline_allocator()
    with tempfile.TemporaryDirectory() as tmp:
        store = kitchen_store(find_shared_data(*REDKITCHEN), Path(tmp) / "store")
        poses = store.poses_gt()
        annotated = [store.frame_ids[0]]
        suggest_frames(store, poses, annotated, 1)  # warm-up: imports, first reads
        picks, total = cpu(lambda: suggest_frames(store, poses, annotated, BUDGET))
        frames, stride = sampled_frames(store.frame_ids, 150, always=annotated)
        prints, reading = cpu(lambda: footprints(store, poses, frames, stride))
        _, greedy = cpu(lambda: greedy_picks(prints, annotated, BUDGET))
        _, depth_only = cpu(lambda: [store.depth_m(f) for f in frames])
        _, uniform = cpu(lambda: np.linspace(0, N_FRAMES - 1, BUDGET + 1).round().astype(int))
        tracemalloc.start()  # peak of one selection, measured apart (tracing slows numpy down)
        suggest_frames(store, poses, annotated, BUDGET)
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
    ids = [int(p.frame_id) for p in picks]
    results = {
        "frames": N_FRAMES,
        "sampled_frames": len(frames),
        "budget": BUDGET,
        "annotated": annotated,
        "seconds_total": round(total, 4),
        "seconds_per_frame": round(total / N_FRAMES, 6),
        "seconds_footprints": round(reading, 4),
        "seconds_greedy": round(greedy, 4),
        "seconds_depth_reading_only": round(depth_only, 4),
        "seconds_uniform_spacing": round(uniform, 6),
        "peak_python_mib": round(peak, 1),
        "picks": [p.frame_id for p in picks],
        "picks_span_frames": int(np.ptp(ids)) if ids else 0,
        "picked_share": round(sum(p.share for p in picks), 4),
    }
    note = (
        f"{BUDGET} frames chosen of {N_FRAMES} ({len(frames)} sampled); "
        f"footprints {reading:.2f} s, greedy {greedy:.3f} s; "
        f"uniform spacing reads nothing"
    )
    results["comparisons"] = [
        comparison("suggest (1,000 frames)", "s", total, "uniform spacing", uniform, target=TARGET_S, note=note),
        comparison(
            "suggest (1,000 frames)",
            "s",
            total,
            "reading the sampled depth maps alone",
            depth_only,
            target=TARGET_S,
            note=f"{len(frames)} depth PNGs of 640x480",
        ),
    ]
    results["max_rss_mib"] = peak_rss_mib()
    print(
        f"suggest: {total:.3f} s for {N_FRAMES} frames ({1000 * total / N_FRAMES:.2f} ms/frame; "
        f"footprints {reading:.3f} s, "
        f"greedy {greedy:.4f} s), peak {peak:.0f} MiB (numpy allocations)"
    )
    write_report("suggest", results)


if __name__ == "__main__":
    main()
