"""Table II read aloud: the mean rows with their intervals, which claims hold, and where the
remaining error is, as one short Markdown page (`tables/propagation_table2_reading.md`) that
`make docs` copies into docs/propagation.md. Every number and every verdict is computed here from the
tables of the run, so the prose cannot drift from them.
"""

from __future__ import annotations

import pandas as pd

from labelprop.evaluation.error_sources import CAUSES
from labelprop.evaluation.family import counted, family_sentence, gain_text, verdict_phrase
from labelprop.evaluation.table2 import FAMILY_METRICS, PRIMARY_METRIC, protocol_block
from labelprop.propagation.table2_runs import OURS

# (difference as spelled in the differences table, what it claims)
CLAIMS = (
    ("projection_paper - optical_flow", "paper 1's claim: its method as written beats the optical-flow baseline"),
    (f"{OURS} - projection_paper", "ours beats paper 1's method as written"),
    (f"{OURS} - optical_flow", "ours beats the optical-flow baseline"),
    (f"{OURS} - projection", "the refinement helps: ours beats ours without it"),
    (f"{OURS} - projection_votes", "ours beats the raw pixel votes"),
    (f"projection_every_keyframe - {OURS}", "reading every keyframe beats reading the two nearest"),
    (
        f"{OURS} - superpixel_oracle",
        "ours beats the superpixel oracle (the ceiling of superpixel-constant labels)",
    ),
)
METRIC_NAMES = {"global": "global", "mean_iou": "IoU"}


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


def interval_text(table: pd.DataFrame, protocol: str, block: int) -> str:
    """What the protocol's intervals are: a t interval over its sequences, or with one sequence
    the block bootstrap over that sequence's frames."""
    sequences = [s for s in dict.fromkeys(table.loc[table["protocol"] == protocol, "sequence"]) if s != "mean"]
    if len(sequences) == 1:
        frames = protocol_block(protocol, block)
        blocks = f"in blocks of {frames} consecutive frames" if frames > 1 else "frame by frame"
        return f"one sequence ({sequences[0]}), 95 % bootstrap interval over its frames, {blocks}"
    return f"mean over the {len(sequences)} sequences, 95 % t interval over them"


def claim_lines(differences: pd.DataFrame, protocol: str) -> list[str]:
    means = differences[(differences["protocol"] == protocol) & (differences["sequence"] == "mean")]
    lines = []
    for difference, claim in CLAIMS:
        rows = means[(means["difference"] == difference) & means["metric"].isin(FAMILY_METRICS)].set_index("metric")
        if rows.empty:
            continue
        parts = [gain_text(rows.loc[m], "value", METRIC_NAMES[m]) for m in FAMILY_METRICS if m in rows.index]
        lines.append(f"- {claim}: {'; '.join(parts)} points: {verdict_phrase(rows, METRIC_NAMES, PRIMARY_METRIC)}.")
    return lines


def family_line(differences: pd.DataFrame) -> str:
    """The sentence declaring Table II's family of claims."""
    means = differences[differences["sequence"] == "mean"].dropna(subset=["family_tests"])
    claims = means["difference"].nunique()
    protocols = means["protocol"].nunique()
    metrics = ", ".join(METRIC_NAMES[m] for m in FAMILY_METRICS)
    what = (
        f"{counted(claims, 'claim')} x {counted(len(FAMILY_METRICS), 'metric')} ({metrics}) x "
        f"{counted(protocols, 'protocol')}"
    )
    return family_sentence(means, what, METRIC_NAMES[PRIMARY_METRIC])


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
    block: int = 1,
) -> str:
    """The page; `note` (e.g. why there is no dense protocol) comes first, then the family of
    claims; `errors_protocol` names the frames the error breakdown read, `block` the dense
    protocol's bootstrap block (propagation.interval_block)."""
    protocols = list(dict.fromkeys(table["protocol"]))
    parts = [note, ""] if note else []
    if differences is not None:
        parts += [family_line(differences), ""]
    for protocol in protocols:
        parts += [
            f"**Protocol `{protocol}`**: {interval_text(table, protocol, block)}.",
            "",
            *mean_rows_markdown(table, protocol),
            "",
            *(claim_lines(differences, protocol) if differences is not None else []),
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
