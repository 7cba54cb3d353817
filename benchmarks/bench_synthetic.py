"""Speed and memory of the synthetic RGB-D renderer on one core.

    python benchmarks/bench_synthetic.py [--frames N] [--width W --height H] [--seed S]
                                         [--room-types NAME ...]

Prints scene build time, frames/s, ms/frame and peak memory, and writes them to
benchmarks/out/synthetic.json, with the renderer's CPU frames/s compared against Open3D's
ray cast alone (RaycastingScene.cast_rays on the same mesh and rays, measured in the same
run), so the report shows what shading and the sensor effects cost on top of the ray cast.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy and Open3D load: measure one core

import argparse  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402
import yaml  # noqa: E402

from benchlib import comparison, peak_rss_mib, pipeline_allocator, write_report  # noqa: E402
from labelprop.datasets.synthetic.render import FrameRenderer, render_sequence  # noqa: E402
from labelprop.datasets.synthetic.scene import build_scene  # noqa: E402
from labelprop.datasets.synthetic.settings import SyntheticSettings  # noqa: E402
from labelprop.open3d_threads import single_threaded  # noqa: E402

REALISTIC = Path(__file__).resolve().parents[1] / "config" / "dataset" / "synthetic.yaml"


def bench_settings(args) -> SyntheticSettings:
    """The realistic default's renderer settings (or the clean world's) at the asked size."""
    render = {} if args.clean else dict(yaml.safe_load(REALISTIC.read_text())["render"])
    render.update(width=args.width, height=args.height, threads=1)
    if args.room_types:
        render["room_types"] = args.room_types
    return SyntheticSettings.from_dict(render)


def ray_cast_cpu_ms(scene, poses, settings) -> float:
    """Median CPU ms of Open3D's ray cast alone: a RaycastingScene of the scene's mesh casting
    the renderer's rays of each pose (built beforehand, outside the timing)."""
    caster = o3d.t.geometry.RaycastingScene(nthreads=1)
    caster.add_triangles(o3d.core.Tensor(scene.vertices), o3d.core.Tensor(scene.triangles))
    renderer = FrameRenderer(scene, settings)
    times = []
    for pose in poses:
        rays = o3d.core.Tensor.from_numpy(
            renderer.ray_table(pose[:3, 3].astype(np.float32), pose[:3, :3].astype(np.float32) @ renderer.camera_rays)
        )
        start = time.process_time()
        caster.cast_rays(rays, nthreads=1)
        times.append((time.process_time() - start) * 1000)
    return float(np.median(times))


def render_comparison(cpu_ms: list[float], cast_ms: float, settings) -> dict:
    ours = 1000 * len(cpu_ms) / sum(cpu_ms)
    peer = 1000 / cast_ms
    note = (
        f"CPU time on one core, median ray cast {cast_ms:.1f} ms of a median frame {np.median(cpu_ms):.1f} ms; "
        "the ray cast alone is the ceiling of any renderer built on it"
    )
    return comparison(
        f"rendering ({settings.width}x{settings.height})",
        "frames/s",
        ours,
        "Open3D ray casting alone",
        peer,
        target=30,
        higher_is_better=True,
        note=note,
    )


def main() -> None:
    pipeline_allocator()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--room-types", nargs="+", help="room types the room is drawn from (default: the config's)")
    parser.add_argument("--clean", action="store_true", help="the clean world (dataset=synthetic_clean) instead")
    args = parser.parse_args()
    settings = bench_settings(args)
    cv2.setNumThreads(1)
    single_threaded()

    start = time.perf_counter()
    scene = build_scene(args.seed, settings)
    build_s = time.perf_counter() - start

    frame_ms, cpu_ms, poses = [], [], []
    frames = render_sequence(scene, args.frames, args.seed, settings)
    start, cpu_start = time.perf_counter(), time.process_time()
    for frame in frames:
        now, cpu_now = time.perf_counter(), time.process_time()
        poses.append(frame.pose)
        frame_ms.append((now - start) * 1000)
        cpu_ms.append((cpu_now - cpu_start) * 1000)
        start, cpu_start = now, cpu_now
    rss_after_render = peak_rss_mib()
    cast_ms = ray_cast_cpu_ms(scene, poses, settings)

    tracemalloc.start()
    for _ in render_sequence(scene, 3, args.seed, settings):
        pass
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    result = {
        "width": args.width,
        "height": args.height,
        "frames": args.frames,
        "seed": args.seed,
        "room_type": scene.layout.room_type,
        "triangles": int(len(scene.triangles)),
        "instances": len(scene.instance_classes),
        "build_s": round(build_s, 3),
        "frames_per_s": round(1000 * len(frame_ms) / sum(frame_ms), 2),
        "ms_per_frame_median": round(float(np.median(frame_ms)), 2),
        "ms_per_frame_min": round(min(frame_ms), 2),
        "ms_per_frame_max": round(max(frame_ms), 2),
        "cpu_ms_per_frame_median": round(float(np.median(cpu_ms)), 2),
        "cpu_frames_per_s": round(1000 * len(cpu_ms) / sum(cpu_ms), 2),
        "world": "clean" if args.clean else "realistic",
        "ray_cast_cpu_ms_median": round(cast_ms, 2),
        "effects_and_shading_cpu_ms_median": round(float(np.median(cpu_ms)) - cast_ms, 2),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "peak_rss_mib": round(rss_after_render, 1),
        "peak_traced_mib_per_frame": round(traced_peak / 2**20, 1),
        "cpu": platform.processor() or platform.machine(),
        "comparisons": [render_comparison(cpu_ms, cast_ms, settings)],
    }
    print(
        f"synthetic {args.width}x{args.height}, {result['triangles']} triangles: build {build_s:.2f} s; "
        f"{result['frames_per_s']} frames/s, {result['ms_per_frame_median']} ms/frame median "
        f"(min {result['ms_per_frame_min']}, max {result['ms_per_frame_max']}) over {args.frames} frames, "
        f"{result['cpu_ms_per_frame_median']} ms CPU/frame ({result['world']} world; Open3D's ray cast alone "
        f"{result['ray_cast_cpu_ms_median']} ms, "
        f"shading and effects {result['effects_and_shading_cpu_ms_median']} ms); "
        f"peak RSS {result['peak_rss_mib']} MiB, numpy peak {result['peak_traced_mib_per_frame']} MiB; "
        f"load average {result['load_average_1min']}"
    )
    write_report("synthetic", result)


if __name__ == "__main__":
    main()
