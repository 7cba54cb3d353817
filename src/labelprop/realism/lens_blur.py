"""Choose dataset.render.lens_blur_px on development scenes: the colour sharpness of rendered
frames against the real Kinect reference, at several blurs.

    python -m labelprop.realism.lens_blur --blur 0.55 0.8 1.0 [--seed-offset 1000] [--workers 2] [--out FILE]

The development scenes are the default experiment's propagation sequences (the same recipes,
lengths and keyframe spacing) under other scene seeds (`seed + seed_offset`), so the blur is
never chosen on the scenes the tables report. Each is rendered at each blur without annotations,
its image statistics measured as the sensor-realism table measures them (realism.sample_frames
sampled frames), and the sharpness set beside the reference at the table's image-size scaling.
Prints one row per blur: the mean sharpness, its ratio to the real frames, within tolerance;
--out keeps the table (Markdown) for docs/realistic_scenes.md (`make docs`).
"""

from __future__ import annotations

import argparse
import copy
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from labelprop.classes import ClassSet
from labelprop.config.compose import compose_config
from labelprop.datasets.generate import write_synthetic_sequence
from labelprop.io import atomic_write_text
from labelprop.realism.comparison import comparison_table
from labelprop.realism.statistics import measure_path


def development_specs(config: dict, seed_offset: int) -> list[dict]:
    """The experiment's propagation sequences under other scene seeds."""
    return [{**spec, "seed": int(spec["seed"]) + seed_offset} for spec in config["experiment"]["propagation_sequences"]]


def sharpness_at(job: tuple[dict, dict, float]) -> tuple[float, object]:
    """(blur, the sequence's statistics) of one development sequence rendered at one blur."""
    config, spec, blur = job
    dataset = copy.deepcopy(config["dataset"])
    dataset["render"]["lens_blur_px"] = blur
    classes = ClassSet.from_dict(config["classes"]["propagation"])
    with tempfile.TemporaryDirectory(prefix="lens_blur_") as tmp:
        store = Path(tmp) / spec["name"]
        write_synthetic_sequence(store, spec, dataset, classes, progress=False, annotated=False)
        return blur, measure_path(store, int(config["realism"]["sample_frames"]))


def blur_table(config: dict, blurs: list[float], seed_offset: int, workers: int):
    """Per blur: mean colour sharpness of the development scenes, ratio to the reference, verdict."""
    jobs = [(config, spec, blur) for blur in blurs for spec in development_specs(config, seed_offset)]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(sharpness_at, jobs))
    rows = []
    for blur in blurs:
        stats = [s for b, s in results if b == blur]
        size = (config["dataset"]["render"]["width"], config["dataset"]["render"]["height"])
        table, _ = comparison_table(stats, [], config["realism"], size)
        row = table.set_index("statistic").loc["color_sharpness"]
        rows.append((blur, float(row["synthetic"]), float(row["ratio"]), row["within_tolerance"]))
    return rows


def blur_markdown(config: dict, rows, seed_offset: int) -> str:
    reference = float(config["realism"]["reference"]["color_sharpness"])
    sequences = len(config["experiment"]["propagation_sequences"])
    lines = [
        f"Colour sharpness of the development scenes (the default experiment's {sequences} "
        f"propagation sequences, scene seeds + {seed_offset}; `python -m labelprop.realism.lens_blur`); "
        f"the real frames: {reference:.4g}; tolerance +/-{100 * float(config['realism']['tolerance']):.0f} %; "
        f"the default: `dataset.render.lens_blur_px={config['dataset']['render']['lens_blur_px']:g}`.",
        "",
        "| lens_blur_px | sharpness | ratio to the real frames | within tolerance |",
        "| --- | --- | --- | --- |",
        *(f"| {blur:g} | {value:.4g} | {ratio:.3f} | {verdict} |" for blur, value, ratio, verdict in rows),
    ]
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--blur", type=float, nargs="+", required=True, help="lens_blur_px values to render")
    parser.add_argument("--seed-offset", type=int, default=1000, help="scene seeds of the development scenes")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="also write the table here (Markdown)")
    parser.add_argument("overrides", nargs="*", help="Hydra overrides of the experiment (default: the default one)")
    args = parser.parse_args(argv)
    config = compose_config(args.overrides)
    text = blur_markdown(config, blur_table(config, args.blur, args.seed_offset, args.workers), args.seed_offset)
    print(text, end="")
    if args.out:
        atomic_write_text(args.out, text)


if __name__ == "__main__":
    main()
