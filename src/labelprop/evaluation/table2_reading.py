"""Table II read aloud: the mean rows with their intervals, which claims hold, and where the
remaining error is, as one short Markdown page (`tables/propagation_table2_reading.md`) that
`make docs` copies into docs/propagation.md. Every number and every verdict is computed here from the
tables of the run, so the prose cannot drift from them.
"""

from __future__ import annotations

import pandas as pd

from labelprop.evaluation.error_sources import CAUSES

# (difference as spelled in the differences table, what it claims)
CLAIMS = (
    ("projection - optical_flow", "projection beats the optical-flow baseline (paper 1's claim)"),
    ("projection - projection_paper", "our decode and occlusion test beat paper 1's method as written"),
    ("projection_refined - projection", "the refined decode beats ours"),
    ("projection_refined - projection_votes", "the refined decode beats the raw pixel votes"),
    (
        "projection_refined - superpixel_oracle",
        "the refined decode beats the superpixel oracle (the ceiling of superpixel-constant labels)",
    ),
)


def _interval(row, metric: str) -> str:
    return f"{row[metric]:.1f} [{row[f'{metric}_ci_low']:.1f}, {row[f'{metric}_ci_high']:.1f}]"


def mean_rows_markdown(table: pd.DataFrame, protocol: str) -> list[str]:
    means = table[(table["protocol"] == protocol) & (table["sequence"] == "mean")]
    lines = ["| method | role | global | average per class | mean IoU |", "|---|---|---|---|---|"]
    for _, row in means.iterrows():
        lines.append(
            f"| {row['method']} | {row['role']} | {_interval(row, 'global')} | "
            f"{_interval(row, 'average_per_class')} | {_interval(row, 'mean_iou')} |"
        )
    return lines


METRIC_NAMES = (("global", "global"), ("mean_iou", "IoU"))


def combined_verdict(verdicts: dict[str, str]) -> str:
    """One word for a claim tested on two metrics: theirs when they agree; "holds for one metric
    only" when one holds and the other cannot tell; otherwise each metric's verdict by name."""
    words = set(verdicts.values())
    if len(words) == 1:
        return words.pop()
    if words == {"holds", "undecided"}:
        return "holds for one metric only"
    if words == {"does not hold", "undecided"}:
        return "does not hold for one metric only"
    return ", ".join(f"{word} for {name}" for name, word in verdicts.items())


def claim_lines(differences: pd.DataFrame, protocol: str) -> list[str]:
    means = differences[(differences["protocol"] == protocol) & (differences["sequence"] == "mean")]
    lines = []
    for difference, claim in CLAIMS:
        rows = means[means["difference"] == difference].set_index("metric")
        if rows.empty:
            continue
        parts = [
            f"{name} {rows.loc[metric, 'value']:+.1f} "
            f"[{rows.loc[metric, 'ci_low']:+.1f}, {rows.loc[metric, 'ci_high']:+.1f}]"
            for metric, name in METRIC_NAMES
            if metric in rows.index
        ]
        verdict = combined_verdict({name: rows.loc[m, "verdict"] for m, name in METRIC_NAMES if m in rows.index})
        lines.append(f"- {claim}: {'; '.join(parts)} points: **{verdict}**.")
    return lines


def error_lines(errors: pd.DataFrame) -> list[str]:
    totals = errors[errors["sequence"] == "all"]
    lines = ["| method | error | " + " | ".join(CAUSES) + " |", "|---|---|" + "---|" * len(CAUSES)]
    for _, row in totals.iterrows():
        lines.append(
            f"| {row['method']} | {row['error']:.2f} | " + " | ".join(f"{row[f'{c} (%)']:.2f}" for c in CAUSES) + " |"
        )
    lines.append("")
    for _, row in totals.iterrows():
        shares = sorted(((row[f"{c} (%)"], c) for c in CAUSES), reverse=True)
        (first, cause), (second, other) = shares[0], shares[1]
        lines.append(
            f"- {row['method']}: {row['error']:.2f} % of the labelled pixels are wrong; the largest share is "
            f"*{cause}* ({first:.2f} points), then *{other}* ({second:.2f})."
        )
    return lines


def reading_markdown(
    table: pd.DataFrame,
    differences: pd.DataFrame,
    errors: pd.DataFrame | None,
    errors_protocol: str = "dense",
    note: str = "",
) -> str:
    """The page; `note` (e.g. why there is no dense protocol) comes first, `errors_protocol` names
    the frames the error breakdown read."""
    protocols = list(dict.fromkeys(table["protocol"]))
    parts = [note, ""] if note else []
    for protocol in protocols:
        parts += [
            f"**Protocol `{protocol}`**: mean over the sequences, 95 % bootstrap interval over sequences.",
            "",
            *mean_rows_markdown(table, protocol),
            "",
            *claim_lines(differences, protocol),
            "",
        ]
    if errors is not None and not errors.empty:
        parts += [
            f"**Where the remaining error is** ({errors_protocol} protocol, % of labelled pixels; "
            "`tables/propagation_table2_errors.md`):",
            "",
            *error_lines(errors),
            "",
        ]
    return "\n".join(parts)
