"""Table III read aloud: the sets' sizes beside the paper's, the mean and spread over seeds under
both schedules, and each claim of paper 1 with its paired test, as one short Markdown page
(`tables/propagation_table3_reading.md`) that `make docs` copies into docs/segnet.md. Every number
and verdict is computed here from the run's tables, so the prose cannot drift from them.
"""

from __future__ import annotations

import pandas as pd

from labelprop.config.segnet import ScheduleConfig
from labelprop.evaluation.family import counted, family_sentence, gain_text, verdict_phrase
from labelprop.evaluation.multiple_testing import CORRECTION
from labelprop.evaluation.paired import TEST_NAME
from labelprop.evaluation.table3 import CEILING, CLAIMS, FLOOR, METRIC_NAMES, METRICS, PRIMARY_METRIC

SCHEDULE_TITLES = {"paper": "paper 1's schedule", "equal": "equal budget", "converged": "trained to convergence"}


def _cell(row, prefix: str, metric: str) -> str:
    value, spread = row.get(f"{prefix}{metric}"), row.get(f"{prefix}{metric}_std")
    if value is None or pd.isna(value):
        return ""
    return f"{value:.1f}" + (f" ± {spread:.1f}" if spread is not None and pd.notna(spread) else "")


def table_lines(table: pd.DataFrame) -> list[str]:
    """Mean ± std over seeds of IoU and global accuracy per set and schedule, with the set sizes."""
    has_equal = "equal_iou" in table
    head = "| training set | images (x GT) | paper 1's images (x GT) | iterations | global | mean IoU |"
    rule = "|---|---|---|---|---|---|"
    if has_equal:
        head += " equal-budget iterations | global | mean IoU |"
        rule += "---|---|---|"
    lines = [head, rule]
    for _, row in table.iterrows():
        bound = row["train_set"] in (FLOOR, CEILING)
        if bound:
            sizes, paper, iterations = "", "", ""
        else:
            sizes = f"{row['images']} ({row['images_per_gt']:.1f}x)"
            paper = f"{row['paper_images']} ({row['paper_images_per_gt']:.1f}x)"
            iterations = f"{row['iterations']}"
            if "stopped_iterations" in row and pd.notna(row["stopped_iterations"]):
                iterations = f"{row['stopped_iterations']} (at most {row['iterations']})"
        line = (
            f"| {row['train_set']} | {sizes} | {paper} | {iterations} | "
            f"{_cell(row, '', 'global')} | {_cell(row, '', 'iou')} |"
        )
        if has_equal:
            equal = "" if bound else f"{row['equal_iterations']}"
            line += f" {equal} | {_cell(row, 'equal_', 'global')} | {_cell(row, 'equal_', 'iou')} |"
        lines.append(line)
    return lines


def claim_lines(tests: pd.DataFrame) -> list[str]:
    """One line per claim and schedule: the gain per metric, p before and after the correction,
    the detectable and the paper's gain, and the verdict."""
    lines = []
    for schedule in dict.fromkeys(tests["schedule"]):
        for _, _, claim in CLAIMS:
            rows = tests[(tests["schedule"] == schedule) & (tests["claim"] == claim)].set_index("metric")
            if rows.empty:
                continue
            parts = "; ".join(gain_text(rows.loc[m], name=METRIC_NAMES[m]) for m in METRICS if m in rows.index)
            lines.append(
                f"- {claim} ({SCHEDULE_TITLES.get(schedule, schedule)}, {int(rows['seeds'].iloc[0])} seeds): {parts}: "
                f"{verdict_phrase(rows, METRIC_NAMES, PRIMARY_METRIC)}."
            )
    return lines


def family_line(tests: pd.DataFrame) -> str:
    """The sentence declaring Table III's family of claims."""
    what = f"{counted(tests['claim'].nunique(), 'claim')} x {counted(tests['metric'].nunique(), 'metric')}"
    if tests["schedule"].nunique() > 1:
        what += (
            f" x {counted(tests['schedule'].nunique(), 'schedule')}, a test of the same two models under both "
            "schedules counted once"
        )
    return family_sentence(tests, what, METRIC_NAMES[PRIMARY_METRIC])


def budget_line(tests: pd.DataFrame) -> str:
    """Whether each gain of GT+Prop-large over GT survives the equal budget: more data, or
    more training (one sentence per metric, on the verdicts after Holm's correction)."""
    if "converged" in set(tests["schedule"]):
        return converged_line(tests)
    if "equal" not in set(tests["schedule"]):
        return (
            "No equal-budget group in this run (segnet.schedule.equal_iterations is null): "
            "data and training length are not told apart."
        )
    claim = CLAIMS[1][2]  # GT+Prop-large beats GT
    sentences = []
    for metric in METRICS:
        of_claim = tests[(tests["claim"] == claim) & (tests["metric"] == metric)].set_index("schedule")
        verdicts = of_claim["verdict_holm"]
        paper, equal = verdicts.get("paper"), verdicts.get("equal")
        name = METRIC_NAMES[metric]
        if paper == "holds" and equal == "holds":
            sentences.append(
                f"in {name} under both schedules: the propagated data, not the longer training, makes the difference"
            )
        elif paper == "holds":
            sentences.append(
                f"in {name} under paper 1's schedule only ({equal} with equal budgets): "
                "the gain cannot be told apart from the longer training"
            )
        elif equal == "holds":
            sentences.append(f"in {name} under the equal budget only (paper's schedule: {paper})")
        else:
            sentences.append(f"in {name} under neither schedule (paper's: {paper}, equal budget: {equal})")
    return f"After {CORRECTION}'s correction, {claim} " + "; ".join(sentences) + "."


def converged_line(tests: pd.DataFrame) -> str:
    """GT+Prop-large against GT when every model trained to its own best validation loss: no
    iteration count to tell apart from the data."""
    claim = CLAIMS[1][2]  # GT+Prop-large beats GT
    of_claim = tests[tests["claim"] == claim].set_index("metric")
    if of_claim.empty:
        return (
            "Every model trained until its score on the validation sequences stopped improving; GT+Prop-large or GT "
            "was not trained."
        )
    verdicts = "; ".join(
        f"{METRIC_NAMES[m]}: {of_claim.loc[m, 'verdict_holm']}" for m in METRICS if m in of_claim.index
    )
    return (
        "Every model trained until its score on the validation sequences stopped improving, so no gain comes from a "
        f"longer schedule. After {CORRECTION}'s correction, {claim}: {verdicts}."
    )


def reading_markdown(table: pd.DataFrame, tests: pd.DataFrame, schedule: ScheduleConfig) -> str:
    seeds = sorted({int(s) for s in schedule.seeds})
    lines = [
        f"**Table III of the run**: mean ± standard deviation over {len(seeds)} seeds ({', '.join(map(str, seeds))}; "
        f"the same seeds for every set), test keyframes of the test sequences, in %.",
        "",
        *table_lines(table),
        "",
        f"Paper 1's claims, gain seed against seed in points, 95 % interval of the mean gain and {TEST_NAME} p-value; "
        f"a claim holds or does not hold at p < 0.05 before the correction, and at {CORRECTION}-adjusted p < 0.05 "
        "after it; otherwise the seeds cannot tell.",
        "",
        family_line(tests),
        "",
        *claim_lines(tests),
        "",
        budget_line(tests),
    ]
    return "\n".join(lines) + "\n"


BOUND_TEXT = {
    FLOOR: "predicting the training labels' most frequent class everywhere",
    CEILING: (
        "the test annotations themselves, shrunk to the network's resolution and grown back (reads the ground truth)"
    ),
}


def floor_note(table: pd.DataFrame) -> str:
    """One sentence per bound row (floor, ceiling) of the table, with its scores."""
    notes = []
    for name, text in BOUND_TEXT.items():
        rows = table[table["train_set"] == name]
        if not rows.empty:
            row = rows.iloc[0]
            notes.append(
                f"{name}: {text} scores global {row['global']:.1f}, average per class {row['per_class']:.1f}, "
                f"mean IoU {row['iou']:.1f}."
            )
    return " ".join(notes)
