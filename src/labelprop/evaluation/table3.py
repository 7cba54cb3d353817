"""Paper 1, Table III: SegNet trained on each training set, scored on the test keyframes,
ours beside the paper's (global, average per-class and mean IoU accuracy, %).

A short training run from scratch ends wherever its seed leads it, so every training set is
trained with each of `segnet.schedule.seeds` (the same seeds for every set: same initial weights), and
the table gives the mean over seeds and their sample standard deviation (`*_std`). Two column
groups: paper 1's schedule, where the Prop-large sets train longer, and an equal budget where
every set trains `equal_iterations` (`equal_*`), so a gain can be told apart from longer
training. Trained to convergence (segnet.stopping), one group instead: each model stops at its
own best validation check, and `stopped_iterations` gives the median of where the seeds stopped.
Each claim of paper 1 is tested on the seed-by-seed gains (`labelprop.evaluation.paired`).
A floor row predicts the training labels' most frequent class everywhere; a ceiling row (an
oracle: it reads the test annotations) scores the annotations themselves after shrinking them to
the network's resolution and growing them back, the best any model at that size can do.
"""

from __future__ import annotations

import cv2
import numpy as np
import pandas as pd

from labelprop.config.segnet import SegnetConfig
from labelprop.evaluation.family import family_columns
from labelprop.evaluation.paired import TEST_NAME, claim_verdict, paired_t
from labelprop.metrics import confusion_matrix, scores
from labelprop.nets.planned import TRAINSETS
from labelprop.paper_numbers import PAPER1_TABLE3, PAPER1_TABLE3_SIZES

METRICS = ("global", "per_class", "iou")
METRIC_NAMES = {"global": "global", "per_class": "average per class", "iou": "mean IoU"}
PRIMARY_METRIC = "iou"  # a claim's headline verdict: IoU cannot be gained by predicting frequent classes alone
# paper 1's claims about its training sets: (better, worse, the claim)
CLAIMS = (
    ("Prop-large", "Prop-small", "Prop-large beats Prop-small"),
    ("GT+Prop-large", "GT", "GT+Prop-large beats GT"),
    ("GT+Prop-small", "GT", "GT+Prop-small beats GT"),
)
FLOOR = "floor: most frequent class"
CEILING = "ceiling (ORACLE): annotations at the network's resolution"
SCHEDULE_PREFIX = {"paper": "", "equal": "equal_", "converged": ""}
STOPPING_CRITERIA = {"iou": "mean IoU", "loss": "class-weighted cross-entropy"}


def _spread(values) -> float:
    return float(np.std(values, ddof=1)) if len(values) > 1 else float("nan")


def stopped_at(losses: pd.DataFrame, criterion: str) -> int:
    """Where a model trained to convergence stopped: the iteration of its best validation check
    by `criterion` (loss: lowest, iou: highest; the first, on a tie), whose weights it keeps.
    losses: the model's losses.csv (validation_<criterion> at each check)."""
    values = losses.dropna(subset=[f"validation_{criterion}"])
    column = values[f"validation_{criterion}"].to_numpy()
    best = int(np.argmin(column) if criterion == "loss" else np.argmax(column))
    return int(values["iteration"].iloc[best])


def runs_table(
    runs: list[dict],
    model_scores: dict[tuple[str, int, int], dict],
    stopped: dict[tuple[str, int, int], int] | None = None,
) -> pd.DataFrame:
    """Every Table III cell's model, one row per (schedule, training set, seed), scores in %.
    runs: `labelprop.nets.train_predict.planned_runs`; model_scores: (set, iterations, seed) ->
    the model's scores.json (global, per_class, iou in [0, 1]); stopped: where the models trained
    to convergence stopped (`stopped_at`), a `stopped` column."""
    records = []
    for run in runs:
        model = (run["trainset"], run["iterations"], run["seed"])
        score = model_scores[model]
        records.append(
            {
                "schedule": run["schedule"],
                "train_set": TRAINSETS[run["trainset"]],
                "iterations": run["iterations"],
                **({"stopped": stopped[model]} if stopped else {}),
                "seed": run["seed"],
                **{m: 100.0 * score[m] for m in METRICS},
            }
        )
    columns = ["schedule", "train_set", "iterations", *(["stopped"] if stopped else []), "seed", *METRICS]
    return pd.DataFrame.from_records(records, columns=columns)


def majority_floor(train_label_counts: np.ndarray, test_confusion_rows: np.ndarray) -> dict:
    """Scores (%) of predicting everywhere the class with the most training pixels (class 0,
    unknown, never), on test pixels whose true classes count `test_confusion_rows`."""
    counts = np.asarray(train_label_counts, dtype=np.int64).copy()
    counts[0] = -1
    majority = int(np.argmax(counts))
    truth = np.asarray(test_confusion_rows, dtype=np.int64)
    confusion = np.zeros((len(truth), len(truth)), dtype=np.int64)
    confusion[1:, majority] = truth[1:]
    result = scores(confusion)
    return {
        "class": majority,
        "global": 100.0 * result["global"],
        "per_class": 100.0 * result["average_per_class"],
        "iou": 100.0 * result["mean_iou"],
    }


def resolution_ceiling(annotations, size: tuple[int, int], n_classes: int) -> dict:
    """Scores (%) of the test annotations shrunk to `size` (width, height) and grown back to their
    own size, nearest neighbour both ways: a prediction at the network's resolution can do no better."""
    confusion = np.zeros((n_classes, n_classes), np.int64)
    for truth in annotations:
        small = cv2.resize(truth, size, interpolation=cv2.INTER_NEAREST)
        confusion += confusion_matrix(
            truth, cv2.resize(small, (truth.shape[1], truth.shape[0]), interpolation=cv2.INTER_NEAREST), n_classes
        )
    result = scores(confusion)
    return {
        "global": 100.0 * result["global"],
        "per_class": 100.0 * result["average_per_class"],
        "iou": 100.0 * result["mean_iou"],
    }


def _bound_row(name: str, bound: dict, runs: pd.DataFrame) -> dict:
    return {
        "train_set": name,
        **{m: bound[m] for m in METRICS},
        **{f"equal_{m}": bound[m] for m in METRICS if "equal" in set(runs["schedule"])},
    }


def segnet_table(
    runs: pd.DataFrame, sizes: dict[str, dict], floor: dict | None = None, ceiling: dict | None = None
) -> pd.DataFrame:
    """One row per training set (the floor first and the ceiling last, when given): set sizes and their ratio to
    GT beside the paper's, then per schedule the iterations, seeds, mean and std of each metric.
    sizes: set name -> {images, gt_images, prop_images}."""
    gt_images = sizes.get("GT", {}).get("images")
    records = []
    if floor is not None:
        records.append(_bound_row(FLOOR, floor, runs))
    for name in dict.fromkeys(runs["train_set"]):
        size = sizes[name]
        paper = PAPER1_TABLE3.get(name, (None,) * 3)
        record = {"train_set": name, **size, "images_per_gt": size["images"] / gt_images if gt_images else float("nan")}
        for schedule, prefix in SCHEDULE_PREFIX.items():
            cell = runs[(runs["train_set"] == name) & (runs["schedule"] == schedule)]
            if cell.empty:
                continue
            record[f"{prefix}iterations"] = int(cell["iterations"].iloc[0])
            if "stopped" in cell:
                record["stopped_iterations"] = int(np.median(cell["stopped"].to_numpy()))
            record[f"{prefix}seeds"] = len(cell)
            for metric in METRICS:
                record[f"{prefix}{metric}"] = float(cell[metric].mean())
                record[f"{prefix}{metric}_std"] = _spread(cell[metric].to_numpy())
        paper_images = PAPER1_TABLE3_SIZES.get(name)
        record.update(
            {
                "paper_images": paper_images,
                "paper_images_per_gt": paper_images / PAPER1_TABLE3_SIZES["GT"] if paper_images else None,
                "paper_global": paper[0],
                "paper_per_class": paper[1],
                "paper_iou": paper[2],
            }
        )
        records.append(record)
    if ceiling is not None:
        records.append(_bound_row(CEILING, ceiling, runs))
    columns = ["train_set", "images", "gt_images", "prop_images", "images_per_gt"]
    for prefix in dict.fromkeys(SCHEDULE_PREFIX.values()):
        columns += [f"{prefix}iterations", *(["stopped_iterations"] if not prefix else []), f"{prefix}seeds"] + [
            f"{prefix}{m}{s}" for m in METRICS for s in ("", "_std")
        ]
    columns += ["paper_images", "paper_images_per_gt", "paper_global", "paper_per_class", "paper_iou"]
    table = pd.DataFrame.from_records(records)
    table = table[[c for c in columns if c in table]]
    for column in (
        "images",
        "gt_images",
        "prop_images",
        "iterations",
        "stopped_iterations",
        "seeds",
        "equal_iterations",
        "equal_seeds",
        "paper_images",
    ):
        if column in table:
            table[column] = table[column].astype("Int64")
    return table


def claim_tests(runs: pd.DataFrame) -> pd.DataFrame:
    """Each claim of paper 1, per schedule and metric: the gain seed against seed (only seeds
    both sets trained), its mean, sd, 95 % interval, the paired t-test and the verdict at
    p < 0.05, the paper's own gain, and the family's columns (`labelprop.evaluation.family`):
    Holm's correction over every claim, schedule and metric, where a test of the same two models
    under both schedules (sets the equal budget trains as long as paper 1's schedule) counts once."""
    records, hypotheses = [], []
    for schedule in dict.fromkeys(runs["schedule"]):
        of_schedule = runs[runs["schedule"] == schedule]
        iterations = of_schedule.groupby("train_set")["iterations"].first()
        for better, worse, claim in CLAIMS:
            if not {better, worse} <= set(of_schedule["train_set"]):
                continue
            for metric in METRICS:
                by_seed = of_schedule.pivot(index="seed", columns="train_set", values=metric)[[better, worse]].dropna()
                test = paired_t(by_seed[better].to_numpy(), by_seed[worse].to_numpy())
                index = METRICS.index(metric)
                hypotheses.append(
                    (better, int(iterations[better]), worse, int(iterations[worse]), metric, tuple(by_seed.index))
                )
                records.append(
                    {
                        "schedule": schedule,
                        "claim": claim,
                        "better": better,
                        "worse": worse,
                        "metric": metric,
                        "primary": metric == PRIMARY_METRIC,
                        "seeds": test["n"],
                        "mean_gain": test["mean_gain"],
                        "sd": test["sd"],
                        "ci_low": test["ci_low"],
                        "ci_high": test["ci_high"],
                        "test": TEST_NAME,
                        "t": test["t"],
                        "p_value": test["p_value"],
                        "verdict": claim_verdict(test["mean_gain"], test["p_value"]),
                        "paper_gain": PAPER1_TABLE3[better][index] - PAPER1_TABLE3[worse][index],
                    }
                )
    tests = pd.DataFrame.from_records(records)
    return family_columns(tests, units="seeds", hypotheses=hypotheses) if records else tests


def gain_over_gt(table: pd.DataFrame, runs: pd.DataFrame | None = None, name: str = "GT+Prop-large") -> dict:
    """Points gained by `name` over GT under the paper's schedule (means over seeds), the
    paper's, and with `runs` for every metric the seed-by-seed gains (`paired_<metric>`) and
    how many seeds `name` wins (`wins_<metric>`)."""
    ours = table.set_index("train_set")
    out = {}
    for metric in METRICS:
        out[metric] = float(ours.loc[name, metric] - ours.loc["GT", metric])
        out[f"paper_{metric}"] = float(ours.loc[name, f"paper_{metric}"] - ours.loc["GT", f"paper_{metric}"])
        if runs is not None:
            first = runs["schedule"].iloc[0] if "schedule" in runs else None  # paper 1's, or the converged one
            paper = runs[runs["schedule"] == first] if first else runs
            by_seed = paper.pivot(index="seed", columns="train_set", values=metric)
            paired = (by_seed[name] - by_seed["GT"]).dropna()
            out[f"paired_{metric}"] = [float(v) for v in paired]
            out[f"wins_{metric}"] = int((paired > 0).sum())
    return out


def trainset_sizes(manifest: dict, slugs) -> dict[str, dict]:
    """Images per training set (all, ground-truth, propagated), keyed by the table's set name;
    manifest: `results/segnet/trainsets.json`."""
    sizes = {}
    for slug in dict.fromkeys(slugs):
        samples = manifest["sets"][slug]
        sizes[TRAINSETS[slug]] = {
            "images": len(samples),
            "gt_images": sum(s["source"] == "gt" for s in samples),
            "prop_images": sum(s["source"] == "prop" for s in samples),
        }
    return sizes


def table_notes(
    table: pd.DataFrame,
    runs: pd.DataFrame,
    segnet: SegnetConfig,
    keyframes: int,
    test_sequences: list[str],
    floor_note: str,
    validation_sequences: list[str] = (),
    best_checks: dict[str, int] | None = None,
) -> str:
    """The notes under Table III: what was scored, how the networks were trained, the floor, and
    GT+Prop-large's gain over GT seed by seed. best_checks (trained to convergence): criterion ->
    the median over models of the iteration of its best check by that criterion (`stopped_at`)."""
    network, training, schedule, stopping = segnet.network, segnet.training, segnet.schedule, segnet.stopping
    seeds = sorted({int(s) for s in schedule.seeds})
    if "converged" in set(runs["schedule"]):
        iterations = (
            f"every set trains until its {STOPPING_CRITERIA.get(stopping.criterion, stopping.criterion)} on the "
            f"validation sequences' annotated frames ({', '.join(validation_sequences)}), checked every "
            f"{stopping.validate_every} iterations, has not improved for {stopping.patience} checks (at most "
            f"{stopping.max_iterations} iterations), and keeps the weights of its best check; stopped_iterations: "
            "the median over seeds of that check's iteration."
        )
        if best_checks:
            iterations += (
                f" Over every model's checks, the median iteration of the lowest validation loss is "
                f"{best_checks['loss']} and of the highest validation IoU {best_checks['iou']}."
            )
    else:
        iterations = (
            f"iterations: paper 1's schedule (the Prop-large sets train {schedule.iterations_large} instead of "
            f"{schedule.iterations_small}, as 50k against 40k); equal_*: every set trains "
            f"{schedule.equal_iterations} iterations."
        )
    notes = [
        f"Global, average per-class and mean IoU accuracy (%) on all {keyframes} annotated keyframes of the test "
        f"sequences ({', '.join(test_sequences)}); class 0 (unknown) ignored. paper_*: paper 1's Table III "
        "(SUN3D); images_per_gt: the set's size over GT's.",
        f"segnet={segnet.name}: widths {list(network.widths)}, convs {list(network.convs)}, "
        f"{network.width}x{network.height}, {training.optimizer} lr {training.lr:g} ({training.lr_schedule} schedule), "
        f"batch {training.batch_size}, median-frequency balancing per training set, trained from scratch; mean over "
        f"seeds {seeds} (the same for every set), *_std = their sample standard deviation. {iterations}",
        floor_note,
        "Claims of paper 1, tested seed against seed, one family with Holm's correction (p before and after it, the "
        "smallest gain the seeds could detect at 80 % power, and the reading after the correction): "
        "propagation_table3_tests.csv.",
    ]
    if {"GT", "GT+Prop-large"} <= set(table.train_set):
        gain = gain_over_gt(table, runs)
        seed_by_seed = "; ".join(
            f"{label} {gain[f'wins_{m}']} of {len(gain[f'paired_{m}'])} "
            f"({', '.join(f'{v:+.1f}' for v in gain[f'paired_{m}'])})"
            for m, label in (("global", "global"), ("per_class", "per-class"), ("iou", "IoU"))
        )
        schedule_name = "trained to convergence" if "converged" in set(runs["schedule"]) else "paper's schedule"
        notes.append(
            f"GT+Prop-large - GT ({schedule_name}): global {gain['global']:+.1f}, per-class "
            f"{gain['per_class']:+.1f}, IoU {gain['iou']:+.1f} points (paper: {gain['paper_global']:+.1f}, "
            f"{gain['paper_per_class']:+.1f}, {gain['paper_iou']:+.1f}). Seeds GT+Prop-large wins, same seed "
            f"against same seed: {seed_by_seed}."
        )
    return "\n\n".join(n for n in notes if n)
