"""Rule segmentation_level_curve: the points (CSV) and figure of Table 1 over StreamGBH's levels."""

from labelprop.evaluation.level_curve import curve_points
from labelprop.figures.level_curve import level_curve_figure
from labelprop.io.artifacts import read_json
from labelprop.io.tables import write_table
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    points = curve_points(
        [spec["name"] for spec in snakemake.params.specs],
        [read_json(path, "StreamGBH level scores", "segmentation_levels") for path in snakemake.input.levels],
        [read_json(path, "segmentation metrics", "segmentation_metrics") for path in snakemake.input.metrics],
    )
    write_table(
        points,
        snakemake.output.csv,
        snakemake.output.md,
        title="Table 1 over StreamGBH's hierarchy levels (paper 2)",
        notes="One row per scene and StreamGBH level (method streamgbh), then ours (consistent) and the two controls "
        "as single points; columns as in mapping_table1. Lower is better for UE and switch_fraction, higher for the "
        "others.",
    )
    level_curve_figure(points, snakemake.output.figure)
