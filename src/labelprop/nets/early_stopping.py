"""Training to convergence: a score on held-out validation frames, checked every few
iterations, decides when a model stops and which weights it keeps (segnet.stopping).

Comparing training sets at one iteration count compares them wherever that count leaves each;
a small set overfits long before a large one has learnt what it can. Stopped at its own best
validation check, each set is scored at its best. Each check measures both the training
objective (class-weighted cross-entropy) and mean IoU; `segnet.stopping.criterion` picks which
decides. On the synthetic scenes the loss starts rising after 50-150 iterations (confident
mistakes on unseen rooms) while both validation and test IoU still climb for several hundred.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

from labelprop.config.segnet import StoppingConfig
from labelprop.metrics import confusion_matrix, scores
from labelprop.nets.data import LabelledImages

CRITERIA = {"loss": "lower", "iou": "higher"}  # segnet.stopping.criterion: which way is better


def validation_scores(
    model: nn.Module, data: LabelledImages, class_weights: torch.Tensor, batch_size: int
) -> dict[str, float]:
    """The training objective (class-weighted cross-entropy over labelled pixels) and the mean
    IoU (%) over every validation image at once: sums over all pixels, so the batch size does not
    change them."""
    device = class_weights.device
    was_training = model.training
    model.eval()
    total, weight = 0.0, 0.0
    confusion = np.zeros((data.n_classes, data.n_classes), np.int64)
    with torch.no_grad():
        for start in range(0, len(data), batch_size):
            indices = np.arange(start, min(start + batch_size, len(data)))
            images, targets = data.batch(indices, np.zeros(len(indices), dtype=bool))
            images, targets = images.to(device), targets.to(device)
            logits = model(images)
            total += float(
                nn.functional.cross_entropy(logits, targets, weight=class_weights, ignore_index=0, reduction="sum")
                .double()
                .cpu()
            )
            weight += float((class_weights[targets] * (targets != 0)).double().sum().cpu())
            predicted = logits.argmax(dim=1).cpu().numpy().astype(np.uint8)
            confusion += confusion_matrix(targets.cpu().numpy().astype(np.uint8), predicted, data.n_classes)
    model.train(was_training)
    return {"loss": total / weight if weight > 0 else float("nan"), "iou": 100.0 * float(scores(confusion)["mean_iou"])}


@dataclass
class EarlyStopping:
    """The checks so far, the best one and its weights; `check` says when to stop."""

    stopping: StoppingConfig
    history: list = field(default_factory=list)  # (iteration, {loss, iou}) of every check
    best_value: float = float("nan")  # the criterion's value at the best check
    best_iteration: int = 0
    best_state: dict | None = None
    checks_since_best: int = 0
    stopped: bool = False

    def __post_init__(self):
        if self.stopping.criterion not in CRITERIA:
            raise ValueError(
                f"segnet.stopping.criterion must be one of {list(CRITERIA)}, found {self.stopping.criterion!r}"
            )

    def due(self, done: int, end: int) -> bool:
        """Whether iteration `done` (1-based) is checked: every validate_every, and the last one."""
        return done % self.stopping.validate_every == 0 or done == end

    def improves(self, value: float) -> bool:
        if not np.isfinite(value):
            return False
        if not np.isfinite(self.best_value):
            return True
        gain = self.best_value - value if CRITERIA[self.stopping.criterion] == "lower" else value - self.best_value
        return gain > self.stopping.min_improvement

    def check(self, done: int, measured: dict[str, float], model: nn.Module) -> bool:
        """Record the check after `done` iterations; keep the weights when the criterion is the best
        so far. True once `patience` checks in a row brought no improvement larger than min_improvement."""
        self.history.append((done, dict(measured)))
        value = measured[self.stopping.criterion]
        if self.improves(value):
            self.best_value, self.best_iteration, self.checks_since_best = value, done, 0
            self.best_state = copy.deepcopy({k: v.detach().cpu() for k, v in model.state_dict().items()})
        else:
            self.checks_since_best += 1
        self.stopped = self.checks_since_best >= self.stopping.patience
        return self.stopped

    def restore_best(self, model: nn.Module) -> None:
        """Load the best check's weights into `model` (unchanged when nothing was checked)."""
        if self.best_state is not None:
            model.load_state_dict(self.best_state)

    def state(self) -> dict:
        return {
            "history": list(self.history),
            "best_value": self.best_value,
            "best_iteration": self.best_iteration,
            "best_state": self.best_state,
            "checks_since_best": self.checks_since_best,
            "stopped": self.stopped,
        }

    def load(self, state: dict) -> None:
        self.history = [(done, dict(measured)) for done, measured in state["history"]]
        self.best_value, self.best_iteration = state["best_value"], state["best_iteration"]
        self.best_state, self.checks_since_best = state["best_state"], state["checks_since_best"]
        self.stopped = state["stopped"]
