"""SegNet training speed and peak memory per iteration on CPU (one core by default).

    .venv/bin/python benchmarks/bench_segnet.py [--threads 1] [--iterations 5]   -> benchmarks/out/segnet.json

Two settings: segnet=cpu at its own resolution (batch as configured) and segnet=paper (full
VGG16 widths) at 640x480, batch 1, a couple of iterations. Each runs in a fresh process so its
peak resident memory is its own. Random images and labels: speed does not depend on content.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from benchlib import peak_rss_mib  # noqa: E402

OUT = Path(__file__).resolve().parent / "out" / "segnet.json"


def measure(variant: str, threads: int, iterations: int, batch: int | None) -> dict:
    os.environ["OMP_NUM_THREADS"] = str(threads)
    import torch

    from labelprop.config import compose_config
    from labelprop.nets.device import deterministic, select_device
    from labelprop.nets.segnet import build_segnet
    from labelprop.nets.training import make_optimizer, weighted_loss

    settings = compose_config([f"segnet={variant}"])["segnet"]
    device = select_device("auto")
    batch = batch or settings["batch_size"]
    width, height = (settings["width"], settings["height"]) if variant == "cpu" else (640, 480)
    with deterministic(0, threads, device):
        model = build_segnet(11, settings["widths"], settings["convs"]).to(device).train()
        optimizer = make_optimizer(model, settings)
        weights = torch.ones(11, device=device)
        weights[0] = 0
        images = torch.randn(batch, 3, height, width, device=device)
        targets = torch.randint(0, 11, (batch, height, width), device=device)
        times = []
        for i in range(iterations + 1):  # the first iteration warms up
            start = time.perf_counter()
            optimizer.zero_grad(set_to_none=True)
            loss = weighted_loss(model(images), targets, weights)
            loss.backward()
            optimizer.step()
            if device.type == "cuda":
                torch.cuda.synchronize()
            if i:
                times.append(time.perf_counter() - start)
    per_iteration = sum(times) / len(times)
    return {
        "variant": variant, "device": device.type, "threads": threads, "resolution": f"{width}x{height}", "batch": batch,
        "parameters": sum(p.numel() for p in model.parameters()), "iterations_timed": len(times),
        "seconds_per_iteration": round(per_iteration, 4), "seconds_per_image": round(per_iteration / batch, 4),
        "peak_rss_mb": peak_rss_mib(),
        "iterations_small": settings["iterations_small"], "iterations_large": settings["iterations_large"],
        "seeds": len(settings["seeds"]),
        "estimated_training_minutes_all_models": round(
            per_iteration * len(settings["seeds"]) * (3 * settings["iterations_small"] + 2 * settings["iterations_large"]) / 60, 1),
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--iterations", type=int, default=5, help="timed iterations of segnet=cpu (paper: 2)")
    parser.add_argument("--child", nargs=3, metavar=("VARIANT", "ITERATIONS", "BATCH"))
    args = parser.parse_args()
    if args.child:
        variant, iterations, batch = args.child
        print(json.dumps(measure(variant, args.threads, int(iterations), int(batch) or None)))
        return
    results = []
    for variant, iterations, batch in (("cpu", args.iterations, 0), ("paper", 2, 1)):
        run = subprocess.run([sys.executable, __file__, "--threads", str(args.threads), "--child", variant, str(iterations), str(batch)],
                             check=True, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": str(args.threads)})
        results.append(json.loads(run.stdout.strip().splitlines()[-1]))
        print(json.dumps(results[-1]))
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"benchmark": "segnet training iteration", "results": results}, indent=1) + "\n")


if __name__ == "__main__":
    main()
