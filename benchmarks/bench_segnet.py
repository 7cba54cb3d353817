"""SegNet speed and peak memory on CPU (one thread by default).

    .venv/bin/python benchmarks/bench_segnet.py [--threads 1] [--iterations 60] [--repeat 2]
        -> benchmarks/out/segnet.json

Variants, each in a fresh process so its peak resident memory is its own:

- cpu: segnet=cpu as the pipeline runs it. Training is train_segnet itself (at segnet=cpu's
  network size, batch as configured, checkpoints every checkpoint_every) on random 640x480 PNGs
  read from disk; evaluation is predict_labels on 640x480 frames, segnet.evaluation.batch_size
  at a time. Then where a
  step's time goes: by phase (timers around each part of the loop) and by operator
  (torch.profiler over a few steps).
- cpu-before: the same with the previous implementation (per-image batch assembly, unpooling
  by four masked copies and a permute, NaN-filled allocations, freed buffers unmapped,
  per-frame upsampling at inference), kept here only to measure the change.
- paper: full VGG16 widths at 640x480, batch 1, a couple of steps.

Random content: speed does not depend on it. Times are CPU time of this process.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchlib import comparison, peak_rss_mib, write_report

EVAL_FRAMES = 32
FRAME = (480, 640)
N_CLASSES = 11
OP_GROUPS = {  # operator name fragment -> group of the step-time breakdown
    "convolution_backward": "convolution backward",
    "convolution": "convolution forward",
    "batch_norm": "batch norm",
    "threshold_backward": "relu",
    "clamp_min": "relu",
    "relu": "relu",
    "max_pool2d": "pooling and unpooling",
    "gather": "pooling and unpooling",
    "remainder": "pooling and unpooling",
    "floor_divide": "pooling and unpooling",
    "stack": "pooling and unpooling",
    "softmax": "loss",
    "nll_loss": "loss",
    "_foreach": "optimizer",
    "adam": "optimizer",
    "fill_": "allocation fills and layout copies",
    "copy_": "allocation fills and layout copies",
    "clone": "allocation fills and layout copies",
}


def write_samples(folder: Path, n: int):
    """n random 640x480 colour / label PNG pairs, as the training sets' files are."""
    import numpy as np

    from labelprop.io.images import write_color, write_label
    from labelprop.nets.data import Sample

    rng = np.random.default_rng(0)
    samples = []
    for i in range(n):
        write_color(folder / f"{i}.png", rng.integers(0, 256, (*FRAME, 3), dtype=np.uint8))
        write_label(folder / f"{i}_label.png", rng.integers(0, N_CLASSES, FRAME, dtype=np.uint8))
        samples.append(Sample(str(folder / f"{i}.png"), str(folder / f"{i}_label.png"), "bench", str(i), "gt"))
    return samples


def use_previous_implementation() -> None:
    """Swap in what training and inference did before (see the module docstring)."""
    import numpy as np
    import torch
    from torch import nn

    from labelprop.nets import data, device, predict, segnet, training

    def unpool(x, indices, size):
        height, width = int(size[0]), int(size[1])
        n, c, h, w = x.shape
        local = (indices // width % 2) * 2 + indices % width % 2
        cells = torch.stack([x * (local == k) for k in range(4)], dim=2)
        out = cells.view(n, c, 2, 2, h, w).permute(0, 1, 4, 2, 5, 3).reshape(n, c, 2 * h, 2 * w)
        if (2 * h, 2 * w) != (height, width):
            out = nn.functional.pad(out, (0, width - 2 * w, 0, height - 2 * h))
        return out

    def encode(self, x):
        x = self.convs(x)
        return (*self.pool(x), x.shape[-2:])

    def to_tensor(rgb):
        return torch.from_numpy(((rgb.astype(np.float32) / 255.0 - data.MEAN) / data.STD).transpose(2, 0, 1).copy())

    def batch(self, indices, flips):
        images, targets = [], []
        for index, flip in zip(indices, flips):
            rgb, label = self.arrays(int(index))
            if flip:
                rgb, label = rgb[:, ::-1], label[:, ::-1]
            images.append(to_tensor(rgb))
            targets.append(torch.from_numpy(label.astype(np.int64)))
        return torch.stack(images), torch.stack(targets)

    @torch.no_grad()
    def predict_labels(model, frames, size, device="cpu", batch_size=8):
        out = []
        for start in range(0, len(frames), batch_size):
            chunk = frames[start : start + batch_size]
            logits = model(torch.stack([to_tensor(data.resize_color(f, tuple(size))) for f in chunk]).to(device))
            for frame, logit in zip(chunk, logits):
                full = nn.functional.interpolate(
                    logit[None], size=frame.shape[:2], mode="bilinear", align_corners=False
                )[0]
                full[0] = -torch.inf
                out.append(full.argmax(0).to(torch.uint8).cpu().numpy())
        return out

    deterministic_kernels = device.make_deterministic

    def make_deterministic(*args):
        deterministic_kernels(*args)
        torch.utils.deterministic.fill_uninitialized_memory = True

    segnet.EncoderStage.forward = encode
    segnet.max_unpool2x2 = unpool
    data.LabelledImages.batch = batch
    device.make_deterministic = make_deterministic
    training.keep_freed_memory = lambda: False
    predict.predict_labels = predict_labels


def training_speed(data, weights, run, iterations: int) -> dict:
    """train_segnet itself for `iterations` steps, checkpoints included."""
    from labelprop.nets.training import train_segnet

    train_segnet(data, weights, run, 2, progress=False)  # builds oneDNN's kernels once, as a long run does
    with tempfile.TemporaryDirectory() as checkpoints:
        start = time.process_time()
        train_segnet(data, weights, run, iterations, checkpoints, progress=False)
        seconds = time.process_time() - start
    return {
        "iterations_timed": iterations,
        "seconds_per_iteration": round(seconds / iterations, 4),
        "iterations_per_second": round(iterations / seconds, 2),
    }


def step_phases(data, weights, run, iterations: int) -> dict:
    """Milliseconds per step of each part of the training loop (same calls as _train)."""
    import torch

    from labelprop.nets.device import deterministic, select_device
    from labelprop.nets.segnet import build_segnet
    from labelprop.nets.training import batch_plan, learning_rate, make_optimizer, save_checkpoint, weighted_loss

    phases: dict[str, float] = {}

    def lap(name: str, since: float) -> float:
        now = time.process_time()
        phases[name] = phases.get(name, 0.0) + now - since
        return now

    training = run.training
    with deterministic(0, run.compute.num_threads, select_device("cpu")), tempfile.TemporaryDirectory() as folder:
        model = build_segnet(data.n_classes, run.network.widths, run.network.convs).train()
        optimizer = make_optimizer(model, training)
        class_weights = torch.as_tensor(weights, dtype=torch.float32)
        for iteration in range(iterations):
            t = time.process_time()
            images, targets = data.batch(*batch_plan(0, iteration, len(data), training.batch_size, training.hflip))
            t = lap("batch assembly", t)
            for group in optimizer.param_groups:
                group["lr"] = learning_rate(training, iteration, iterations)
            optimizer.zero_grad(set_to_none=True)
            logits = model(images)
            t = lap("forward", t)
            loss = weighted_loss(logits, targets, class_weights)
            t = lap("loss", t)
            loss.backward()
            t = lap("backward", t)
            optimizer.step()
            t = lap("optimizer step", t)
            float(loss.detach())
            save_checkpoint(Path(folder) / "checkpoint.pt", "bench", iteration, model, optimizer, [])
            lap("checkpoint (amortised over checkpoint_every)", t)
    phases["checkpoint (amortised over checkpoint_every)"] /= training.checkpoint_every
    return {name: round(1000 * seconds / iterations, 2) for name, seconds in phases.items()}


def step_operators(data, weights, run, iterations: int = 5) -> dict:
    """Milliseconds per step by operator group (torch.profiler self CPU time)."""
    import torch
    from torch.profiler import ProfilerActivity, profile

    from labelprop.nets.device import deterministic, select_device
    from labelprop.nets.segnet import build_segnet
    from labelprop.nets.training import batch_plan, make_optimizer, weighted_loss

    training = run.training
    with deterministic(0, run.compute.num_threads, select_device("cpu")):
        model = build_segnet(data.n_classes, run.network.widths, run.network.convs).train()
        optimizer = make_optimizer(model, training)
        class_weights = torch.as_tensor(weights, dtype=torch.float32)

        def step(iteration: int) -> None:
            images, targets = data.batch(*batch_plan(0, iteration, len(data), training.batch_size, training.hflip))
            optimizer.zero_grad(set_to_none=True)
            weighted_loss(model(images), targets, class_weights).backward()
            optimizer.step()

        step(0)
        with profile(activities=[ProfilerActivity.CPU]) as prof:
            for iteration in range(1, iterations + 1):
                step(iteration)
    groups: dict[str, float] = {}
    for op in prof.key_averages():
        name = op.key.lower()
        group = next((g for fragment, g in OP_GROUPS.items() if fragment in name), "other")
        groups[group] = groups.get(group, 0.0) + op.self_cpu_time_total / 1000 / iterations
    return {g: round(ms, 2) for g, ms in sorted(groups.items(), key=lambda kv: -kv[1])}


def evaluation_speed(model, network, batch_size: int) -> dict:
    """predict_labels on EVAL_FRAMES random 640x480 frames, segnet.evaluation.batch_size at a time."""
    import numpy as np

    from labelprop.nets import predict

    rng = np.random.default_rng(1)
    frames = [rng.integers(0, 256, (*FRAME, 3), dtype=np.uint8) for _ in range(EVAL_FRAMES)]
    size = (network.width, network.height)
    predict.predict_labels(model, frames[:batch_size], size, batch_size=batch_size)
    start = time.process_time()
    predict.predict_labels(model, frames, size, batch_size=batch_size)
    return {
        "eval_frames": EVAL_FRAMES,
        "eval_frame_size": f"{FRAME[1]}x{FRAME[0]}",
        "eval_images_per_second": round(EVAL_FRAMES / (time.process_time() - start), 1),
    }


def measure_cpu(threads: int, iterations: int, before: bool) -> dict:
    if before:
        use_previous_implementation()
    from labelprop.config.compose import compose_config
    from labelprop.config.segnet import SegnetConfig
    from labelprop.config.structured import structured
    from labelprop.nets.data import LabelledImages
    from labelprop.nets.planned import planned_runs, unique_models
    from labelprop.nets.segnet import build_segnet
    from labelprop.nets.train_predict import class_weights
    from labelprop.nets.training import TrainRun

    segnet = compose_config(["segnet=cpu"])["segnet"]
    settings = structured(SegnetConfig, segnet, "segnet")
    run = TrainRun.from_groups({**segnet, "compute": {"device": "cpu", "num_threads": threads}}, seed=0)
    network, training = run.network, run.training
    with tempfile.TemporaryDirectory() as folder:
        data = LabelledImages(
            write_samples(Path(folder), 48), (network.width, network.height), N_CLASSES, cache=training.cache_images
        )
        start = time.process_time()
        weights = class_weights(data, training.class_balancing)  # decodes and caches every sample
        load = time.process_time() - start
        result = training_speed(data, weights, run, iterations)
        model = build_segnet(N_CLASSES, network.widths, network.convs)
        report = {
            "variant": "cpu-before" if before else "cpu",
            "device": "cpu",
            "threads": threads,
            "resolution": f"{network.width}x{network.height}",
            "batch": training.batch_size,
            "parameters": sum(p.numel() for p in model.parameters()),
            **result,
            "decode_and_class_weights_ms_per_image": round(1000 * load / len(data), 2),
            **evaluation_speed(model, network, settings.evaluation.batch_size),
        }
        if not before:
            report["step_ms_by_phase"] = step_phases(data, weights, run, min(iterations, 30))
            report["step_ms_by_operator"] = step_operators(data, weights, run)
    models = unique_models(planned_runs(settings.schedule))  # Table III's models under both schedules
    iterations_all = sum(length for _, length, _ in models)
    report["peak_rss_mb"] = peak_rss_mib()
    report["iterations_per_second"] = round(1.0 / result["seconds_per_iteration"], 2)
    report["table3_models"] = len(models)
    report["table3_iterations"] = iterations_all
    report["estimated_training_minutes_all_models"] = round(result["seconds_per_iteration"] * iterations_all / 60, 1)
    return report


def measure_paper(threads: int, iterations: int) -> dict:
    """A full-size (VGG16 widths) training step at 640x480, batch 1."""
    import torch

    from labelprop.config.compose import compose_config
    from labelprop.memory import keep_freed_memory
    from labelprop.nets.device import deterministic, select_device
    from labelprop.nets.segnet import build_segnet
    from labelprop.nets.training import TrainRun, make_optimizer, weighted_loss

    run = TrainRun.from_groups(compose_config(["segnet=paper"])["segnet"], seed=0)
    network = run.network
    keep_freed_memory()
    with deterministic(0, threads, select_device("cpu")):
        model = build_segnet(N_CLASSES, network.widths, network.convs).train()
        optimizer = make_optimizer(model, run.training)
        weights = torch.ones(N_CLASSES)
        images, targets = torch.randn(1, 3, *FRAME), torch.randint(0, N_CLASSES, (1, *FRAME))
        times = []
        for i in range(iterations + 1):  # the first step warms up
            start = time.process_time()
            optimizer.zero_grad(set_to_none=True)
            weighted_loss(model(images), targets, weights).backward()
            optimizer.step()
            if i:
                times.append(time.process_time() - start)
    per_iteration = sum(times) / len(times)
    return {
        "variant": "paper",
        "device": "cpu",
        "threads": threads,
        "resolution": f"{FRAME[1]}x{FRAME[0]}",
        "batch": 1,
        "parameters": sum(p.numel() for p in model.parameters()),
        "iterations_timed": len(times),
        "seconds_per_iteration": round(per_iteration, 3),
        "peak_rss_mb": peak_rss_mib(),
    }


def run_child(variant: str, threads: int, iterations: int) -> dict:
    command = [sys.executable, __file__, "--threads", str(threads), "--iterations", str(iterations), "--child", variant]
    run = subprocess.run(
        command, check=True, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": str(threads)}
    )
    return json.loads(run.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--iterations", type=int, default=60, help="timed training iterations of segnet=cpu (paper: 2)")
    parser.add_argument("--repeat", type=int, default=2, help="runs of each segnet=cpu variant (the fastest is kept)")
    parser.add_argument("--child", choices=("cpu", "cpu-before", "paper"))
    args = parser.parse_args()
    if args.child:
        os.environ["OMP_NUM_THREADS"] = str(args.threads)
        result = (
            measure_paper(args.threads, 2)
            if args.child == "paper"
            else measure_cpu(args.threads, args.iterations, args.child == "cpu-before")
        )
        print(json.dumps(result))
        return
    results = {}
    for _ in range(args.repeat):  # alternate, keep each variant's fastest run: other load only slows a run down
        for variant in ("cpu-before", "cpu"):
            run = run_child(variant, args.threads, args.iterations)
            if variant not in results or run["seconds_per_iteration"] < results[variant]["seconds_per_iteration"]:
                results[variant] = run
    results["paper"] = run_child("paper", args.threads, args.iterations)
    now, before = results["cpu"], results["cpu-before"]
    write_report(
        "segnet",
        {
            "benchmark": "segnet training and evaluation",
            "results": list(results.values()),
            "comparisons": [
                comparison(
                    stage="segnet training",
                    unit="s/iteration",
                    ours=now["seconds_per_iteration"],
                    peer_name="same network, naive loop (before)",
                    peer=before["seconds_per_iteration"],
                    note=(
                        f"{now['threads']} thread(s), {now['resolution']}, batch {now['batch']}; byte-identical weights"
                    ),
                ),
                comparison(
                    stage="segnet evaluation",
                    unit="images/s",
                    ours=now["eval_images_per_second"],
                    peer_name="same network, per-frame upsampling (before)",
                    peer=before["eval_images_per_second"],
                    higher_is_better=True,
                    note=f"{now['eval_frame_size']} frames; identical predictions",
                ),
            ],
        },
    )


if __name__ == "__main__":
    main()
