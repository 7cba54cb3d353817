"""SegNet training: weighted cross-entropy (class 0 ignored), iteration-based as in paper 1,
checkpointed so an interrupted run resumes to the same final weights.

With segnet.stopping.validate_every set, the model is scored on the validation frames every so
many iterations and the model stops at its best check (labelprop.nets.early_stopping).

Determinism: the batch of iteration i (sample indices and flips) is drawn from a generator
seeded by (seed, i), so it does not depend on what ran before; the model, optimiser state and
iteration count are all in the checkpoint. A checkpoint is only resumed when its key (a hash
of the settings, samples and class weights) matches, so a changed config starts afresh.
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np
import torch
from torch import nn
from tqdm import tqdm

from labelprop.config.segnet import ComputeConfig, NetworkConfig, StoppingConfig, TrainingConfig
from labelprop.config.structured import structured
from labelprop.io.atomic import atomic_path
from labelprop.memory import keep_freed_memory
from labelprop.nets.data import LabelledImages
from labelprop.nets.device import deterministic, job_compute, select_device
from labelprop.nets.early_stopping import EarlyStopping, validation_scores
from labelprop.nets.segnet import SegNet, build_segnet

log = logging.getLogger("labelprop")
CHECKPOINT = "checkpoint.pt"


@dataclass(frozen=True)
class TrainRun:
    """What one model's training reads: rule segnet_train's groups and the job's seed."""

    network: NetworkConfig
    training: TrainingConfig
    compute: ComputeConfig
    seed: int
    stopping: StoppingConfig = field(default_factory=StoppingConfig)

    @property
    def validates(self) -> bool:
        return self.stopping.validate_every is not None

    @classmethod
    def from_groups(cls, segnet: Mapping, seed: int, num_threads: int | None = None) -> "TrainRun":
        """From the composed `segnet` group's plain dicts (network, training, compute and, where
        given, stopping); the job's thread count, where given, replaces compute.num_threads
        (device.job_compute)."""
        return cls(
            structured(NetworkConfig, segnet["network"], "segnet.network"),
            structured(TrainingConfig, segnet["training"], "segnet.training"),
            job_compute(segnet["compute"], num_threads),
            int(seed),
            structured(StoppingConfig, segnet.get("stopping", {}), "segnet.stopping"),
        )


@dataclass
class TrainResult:
    model: SegNet
    losses: list = field(default_factory=list)  # (iteration, loss) every iteration
    resumed_from: int = 0
    validation: list = field(default_factory=list)  # (iteration, {loss, iou}) of every check
    best_iteration: int | None = None  # the check whose weights the model has (training to convergence)


def make_optimizer(model: nn.Module, training: TrainingConfig) -> torch.optim.Optimizer:
    if training.optimizer == "sgd":
        return torch.optim.SGD(
            model.parameters(), lr=training.lr, momentum=training.momentum, weight_decay=training.weight_decay
        )
    if training.optimizer == "adam":
        return torch.optim.Adam(model.parameters(), lr=training.lr, weight_decay=training.weight_decay)
    raise ValueError(f"segnet.training.optimizer must be sgd or adam, found {training.optimizer!r}")


LR_SCHEDULES = ("constant", "poly", "cosine")


def learning_rate(training: TrainingConfig, iteration: int, iterations: int) -> float:
    """Step size of `iteration` (0-based) of `iterations`: constant (paper 1's solver), poly
    (base * (1 - t)^power, as DeepLab) or cosine, t the fraction of training done. A function
    of the iteration alone, so a resumed run takes the same steps."""
    base, schedule = training.lr, training.lr_schedule
    done = iteration / max(1, iterations)
    if schedule == "constant":
        return base
    if schedule == "poly":
        return base * (1.0 - done) ** training.lr_power
    if schedule == "cosine":
        return base * 0.5 * (1.0 + np.cos(np.pi * done))
    raise ValueError(f"segnet.training.lr_schedule must be one of {LR_SCHEDULES}, found {schedule!r}")


def weighted_loss(logits: torch.Tensor, target: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """Class-weighted cross-entropy over labelled pixels (a batch with none gives 0)."""
    if not bool((target != 0).any()):
        return logits.sum() * 0.0
    if logits.device.type == "cuda":
        return _one_hot_weighted_loss(logits, target, weights)
    return nn.functional.cross_entropy(logits, target, weight=weights, ignore_index=0)


def _one_hot_weighted_loss(logits: torch.Tensor, target: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """The same loss from elementwise products and sums only: CUDA's weighted NLL kernels add
    with atomics in a varying order, so two GPU runs would drift apart in the last bits."""
    picked = (
        nn.functional.log_softmax(logits, dim=1) * nn.functional.one_hot(target, logits.shape[1]).permute(0, 3, 1, 2)
    ).sum(dim=1)
    pixel_weights = weights[target] * (target != 0)
    return -(pixel_weights * picked).sum() / pixel_weights.sum()


def batch_plan(seed: int, iteration: int, n_samples: int, batch_size: int, hflip: bool):
    rng = np.random.default_rng([seed, iteration])
    indices = rng.choice(n_samples, size=batch_size, replace=n_samples < batch_size)
    flips = rng.random(batch_size) < 0.5 if hflip else np.zeros(batch_size, dtype=bool)
    return indices, flips


def run_key(
    run: TrainRun, data: LabelledImages, weights: np.ndarray, iterations: int, validation: LabelledImages | None = None
) -> str:
    settings = asdict(run)
    if not run.validates:  # the stopping group is unused: checkpoints of fixed-length runs stay valid
        del settings["stopping"]
    blob = json.dumps(
        {
            "settings": settings,
            "samples": [s.to_dict() for s in data.samples],
            **({"validation": [s.to_dict() for s in validation.samples]} if validation is not None else {}),
            "weights": [round(float(w), 9) for w in weights],
            "iterations": iterations,
        },
        sort_keys=True,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def save_torch(path: Path, obj) -> None:
    """torch.save through memory, then one atomic write: saved to a file, the archive's inner
    folder would take the temporary file's random name, so equal weights gave unequal bytes."""
    buffer = io.BytesIO()
    torch.save(obj, buffer)
    with atomic_path(path) as tmp:
        Path(tmp).write_bytes(buffer.getvalue())


def save_checkpoint(path: Path, key: str, iteration: int, model, optimizer, losses, stopper=None) -> None:
    save_torch(
        path,
        {
            "key": key,
            "iteration": iteration,
            "model": model.state_dict(),
            "optimizer": optimizer.state_dict(),
            "losses": losses,
            **({"stopping": stopper.state()} if stopper is not None else {}),
        },
    )


def train_segnet(
    data: LabelledImages,
    weights: np.ndarray,
    run: TrainRun,
    iterations: int,
    checkpoint_dir: str | Path | None = None,
    progress: bool = True,
    stop_after: int | None = None,
    validation: LabelledImages | None = None,
) -> TrainResult:
    """Train for `iterations` (the cap, when run.stopping validates on `validation`); `stop_after`
    ends early (as an interruption would, for tests)."""
    if run.validates and validation is None:
        raise ValueError("segnet.stopping.validate_every is set but no validation frames were given")
    device = select_device(run.compute.device)
    keep_freed_memory()
    with deterministic(run.seed, run.compute.num_threads, device):
        return _train(data, weights, run, iterations, device, checkpoint_dir, progress, stop_after, validation)


def _train(
    data, weights, run: TrainRun, iterations, device, checkpoint_dir, progress, stop_after, validation
) -> TrainResult:
    training = run.training
    model = build_segnet(data.n_classes, run.network.widths, run.network.convs).to(device)
    optimizer = make_optimizer(model, training)
    class_weights = torch.as_tensor(weights, dtype=torch.float32, device=device)
    stopper = EarlyStopping(run.stopping) if run.validates else None
    key = run_key(run, data, weights, iterations, validation if run.validates else None)
    start, losses = 0, []
    checkpoint = Path(checkpoint_dir) / CHECKPOINT if checkpoint_dir else None
    if checkpoint is not None and checkpoint.is_file():
        state = torch.load(checkpoint, map_location=device, weights_only=False)
        if state.get("key") == key:
            model.load_state_dict(state["model"])
            optimizer.load_state_dict(state["optimizer"])
            start, losses = state["iteration"], list(state["losses"])
            if stopper is not None:
                stopper.load(state["stopping"])
            log.info("resuming from %s at iteration %d", checkpoint, start)
        else:
            log.info("ignoring %s: written for other settings or data", checkpoint)
    model.train()
    end = iterations if stop_after is None else min(iterations, stop_after)
    if stopper is not None and stopper.stopped:
        start = end  # stopped before the interruption: nothing left to train
    bar = tqdm(range(start, end), initial=start, total=iterations, desc="segnet", disable=not progress, mininterval=2.0)
    for iteration in bar:
        indices, flips = batch_plan(run.seed, iteration, len(data), training.batch_size, training.hflip)
        images, targets = data.batch(indices, flips)
        images, targets = images.to(device), targets.to(device)
        for group in optimizer.param_groups:
            group["lr"] = learning_rate(training, iteration, iterations)
        optimizer.zero_grad(set_to_none=True)
        loss = weighted_loss(model(images), targets, class_weights)
        loss.backward()
        optimizer.step()
        losses.append((iteration + 1, float(loss.detach())))
        bar.set_postfix(loss=f"{losses[-1][1]:.3f}", refresh=False)
        done = iteration + 1
        stop = False
        if stopper is not None and stopper.due(done, iterations):
            checked = validation_scores(model, validation, class_weights, training.batch_size)
            stop = stopper.check(done, checked, model)
            bar.set_postfix(loss=f"{losses[-1][1]:.3f}", validation_iou=f"{checked['iou']:.1f}", refresh=False)
        if checkpoint is not None and (done % training.checkpoint_every == 0 or done == end or stop):
            save_checkpoint(checkpoint, key, done, model, optimizer, losses, stopper)
        if stop:
            patience = run.stopping.patience
            log.info(
                "no better validation %s than %.4f for %d checks: stopped at %d",
                run.stopping.criterion,
                stopper.best_value,
                patience,
                done,
            )
            break
    bar.close()
    if stopper is None:
        return TrainResult(model.eval(), losses, start)
    stopper.restore_best(model)
    return TrainResult(model.eval(), losses, start, list(stopper.history), stopper.best_iteration)


def save_model(
    path: str | Path, model: SegNet, network: NetworkConfig, weights: np.ndarray, size: tuple[int, int]
) -> None:
    """Weights plus what is needed to rebuild the network and read images for it."""
    meta = {
        "n_classes": model.n_classes,
        "widths": list(network.widths),
        "convs": list(network.convs),
        "size": list(size),
        "class_weights": [float(w) for w in weights],
    }
    save_torch(path, {"meta": meta, "model": {k: v.cpu() for k, v in model.state_dict().items()}})


def load_model(path: str | Path, device: torch.device | str = "cpu") -> tuple[SegNet, dict]:
    state = torch.load(path, map_location=device, weights_only=False)
    meta = state["meta"]
    model = build_segnet(meta["n_classes"], meta["widths"], meta["convs"]).to(device)
    model.load_state_dict(state["model"])
    return model.eval(), meta
