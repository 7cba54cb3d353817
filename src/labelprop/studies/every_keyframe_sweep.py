"""Choose projection_every_keyframe's weights on the development split, never on the test set.

    python -m labelprop.studies.every_keyframe_sweep [--cores 2] [--out build/every_keyframe_sweep.md] [--table-only]

For each setting of SETTINGS, Snakemake builds Table II of experiment=dev (results_dev/: the
default experiment's recipes under other scene seeds) with the setting as Hydra overrides; the
weights are the rule's params, not its variant name, so each setting reruns only
projection_every_keyframe and the table, in the same folder, and the rows are read before the
next setting replaces them. Reports each setting's dense-protocol mean row beside ours
(projection_refined, which no setting changes), its share of *unseen* errors, and which setting
is best (highest mean IoU, ties to the one listed first); the schema's default should be it.
`--out` keeps the Markdown for docs/propagation.md (`make docs`) and the rows beside it (.json);
`--table-only` writes the Markdown again from those rows (after the default was set), running nothing.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from dataclasses import asdict
from pathlib import Path

import pandas as pd

from labelprop.config.propagation import EveryKeyframeConfig
from labelprop.io import atomic_write_text
from labelprop.propagation.propagate import EVERY_KEYFRAME
from labelprop.propagation.table2_runs import OURS

REPO = Path(__file__).resolve().parents[3]
EXPERIMENT = "dev"
RESULTS = REPO / "results_dev"

# (time_scale_frames, angle_scale_deg, min_weight) at max_keyframes 6: the setting fixed before
# any run scored the method, keyframes read whatever they weigh, flatter weights, and both
SETTINGS = ((100.0, 30.0, 0.05), (100.0, 30.0, 0.0), (300.0, 60.0, 0.05), (300.0, 60.0, 0.0))


def overrides(setting: tuple[float, float, float]) -> list[str]:
    time_scale, angle_scale, min_weight = setting
    return [
        f"experiment={EXPERIMENT}",
        f"every_keyframe.time_scale_frames={time_scale}",
        f"every_keyframe.angle_scale_deg={angle_scale}",
        f"every_keyframe.min_weight={min_weight}",
    ]


def build_table(setting, cores: int) -> None:
    listed = ",".join(f'"{o}"' for o in overrides(setting))
    command = [
        sys.executable,
        "-m",
        "snakemake",
        "--workflow-profile",
        str(REPO / "workflow" / "profiles" / "default"),
        "-j",
        str(cores),
        str(RESULTS.relative_to(REPO) / "tables" / "propagation_table2.csv"),
        "--config",
        f"overrides=[{listed}]",
    ]
    result = subprocess.run(command, cwd=REPO, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"Table II of experiment={EXPERIMENT} failed:\n{result.stderr[-3000:]}")


# the rows that bound the sweep: the floors and the ceiling (an oracle: it reads the ground truth)
BOUNDS = ("copy_previous_keyframe", "copy_nearest_keyframe", "superpixel_oracle")
CLAIM = f"{EVERY_KEYFRAME} - {OURS}"  # as Table II's differences table spells it


def dense_means(tables: Path) -> dict[str, dict]:
    """method -> the dense protocol's mean row (global, mean IoU and its 95 % interval, role;
    unseen % for the methods the error breakdown reads), and "claim" -> the every-keyframe
    method's mean IoU gain over ours with its interval and Holm-corrected verdict."""
    table = pd.read_csv(tables / "propagation_table2.csv")
    errors = pd.read_csv(tables / "propagation_table2_errors.csv")
    differences = pd.read_csv(tables / "propagation_table2_differences.csv")
    means = table[(table["protocol"] == "dense") & (table["sequence"] == "mean")].set_index("method")
    unseen = errors.groupby("method").apply(lambda g: (g["unseen (%)"] * g["labelled"]).sum() / g["labelled"].sum())
    rows = {
        method: {
            "role": str(means.loc[method, "role"]),
            "global": float(means.loc[method, "global"]),
            "mean_iou": float(means.loc[method, "mean_iou"]),
            "mean_iou_ci": [float(means.loc[method, "mean_iou_ci_low"]), float(means.loc[method, "mean_iou_ci_high"])],
            **({"unseen": float(unseen[method])} if method in unseen.index else {}),
        }
        for method in (*BOUNDS, OURS, EVERY_KEYFRAME)
    }
    claim = differences[
        (differences["protocol"] == "dense")
        & (differences["difference"] == CLAIM)
        & (differences["sequence"] == "mean")
        & (differences["metric"] == "mean_iou")
    ].iloc[0]
    rows["claim"] = {
        "gain": float(claim["value"]),
        "ci": [float(claim["ci_low"]), float(claim["ci_high"])],
        "p_holm": float(claim["p_holm"]),
        "verdict": str(claim["verdict_holm"]),
    }
    return rows


def sweep_markdown(rows: list[dict]) -> str:
    default = asdict(EveryKeyframeConfig())
    best = max(range(len(rows)), key=lambda i: (rows[i]["mean_iou"], -i))
    lines = [
        f"Development split (experiment={EXPERIMENT}, 8 sequences), dense protocol, mean rows; ours "
        f"({OURS}): global {rows[0]['ours_global']:.2f}, mean IoU {rows[0]['ours_mean_iou']:.2f}, "
        f"unseen {rows[0]['ours_unseen']:.2f} % of the labelled pixels.",
        "",
        "| time_scale_frames | angle_scale_deg | min_weight | global | mean IoU | IoU - ours | unseen (%) |",
        "|---|---|---|---|---|---|---|",
    ]
    for i, row in enumerate(rows):
        mark = " **best**" if i == best else ""
        lines.append(
            f"| {row['time_scale_frames']:g} | {row['angle_scale_deg']:g} | {row['min_weight']:g} | "
            f"{row['global']:.2f} | {row['mean_iou']:.2f}{mark} | {row['mean_iou'] - row['ours_mean_iou']:+.2f} | "
            f"{row['unseen']:.2f} |"
        )
    chosen = rows[best]
    is_default = all(chosen[k] == default[k] for k in ("time_scale_frames", "angle_scale_deg", "min_weight"))
    if "bounds" in rows[0]:  # what bounds every setting, from the first setting's table (no setting changes it)
        lines += ["", "| row | role | global | mean IoU [95 % t interval] |", "|---|---|---|---|"]
        for method, row in rows[0]["bounds"].items():
            low, high = row["mean_iou_ci"]
            interval = f"{row['mean_iou']:.2f} [{low:.2f}, {high:.2f}]"
            lines.append(f"| {method} | {row['role']} | {row['global']:.2f} | {interval} |")
        lines += [
            "",
            f'Claim "reading every keyframe beats ours" (dense mean IoU, {CLAIM}, Holm-corrected over '
            "Table II's family of the dev split):",
        ]
        for row in rows:
            claim = row["claim"]
            lines.append(
                f"- {row['time_scale_frames']:g} / {row['angle_scale_deg']:g} / {row['min_weight']:g}: "
                f"mean IoU {row['mean_iou']:.2f} [{row['mean_iou_ci'][0]:.2f}, {row['mean_iou_ci'][1]:.2f}], gain "
                f"{claim['gain']:+.2f} [{claim['ci'][0]:+.2f}, {claim['ci'][1]:+.2f}], Holm p = {claim['p_holm']:.2g}: "
                f"**{claim['verdict']}**"
            )
    lines += [
        "",
        (
            "The schema's default is the best setting of this sweep."
            if is_default
            else "The schema's default is not the best setting of this sweep: set "
            f"time_scale_frames {chosen['time_scale_frames']:g}, angle_scale_deg {chosen['angle_scale_deg']:g}, "
            f"min_weight {chosen['min_weight']:g}."
        ),
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--out", type=Path, help="write the Markdown table here (and its rows beside it, .json)")
    parser.add_argument("--table-only", action="store_true", help="rewrite the Markdown from the rows --out kept")
    args = parser.parse_args(argv)
    if args.table_only:
        if args.out is None or not args.out.with_suffix(".json").is_file():
            raise SystemExit("--table-only reads the rows a sweep kept beside --out (.json): run the sweep first")
        atomic_write_text(args.out, sweep_markdown(json.loads(args.out.with_suffix(".json").read_text())))
        return
    rows = []
    for setting in SETTINGS:
        build_table(setting, args.cores)
        means = dense_means(RESULTS / "tables")
        rows.append(
            {
                **dict(zip(("time_scale_frames", "angle_scale_deg", "min_weight"), setting)),
                **means[EVERY_KEYFRAME],
                **{f"ours_{k}": v for k, v in means[OURS].items()},
                "claim": means["claim"],
                "bounds": {m: means[m] for m in (*BOUNDS[:2], OURS, BOUNDS[2])},
            }
        )
        print(rows[-1], flush=True)
    markdown = sweep_markdown(rows)
    print(markdown)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(args.out.with_suffix(".json"), json.dumps(rows, indent=1) + "\n")
        atomic_write_text(args.out, markdown)


if __name__ == "__main__":
    main()
