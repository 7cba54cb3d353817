"""Rule realism_table: sensor statistics of every propagation sequence and of the clean world,
beside the real Kinect reference (config/realism/reference.yaml)."""

import cv2

from labelprop.io import FrameStore
from labelprop.io.tables import write_table
from labelprop.logs import log_to
from labelprop.realism.comparison import comparison_table
from labelprop.realism.statistics import measure_path

cv2.setNumThreads(1)  # one core per job, as the other rules

with log_to(snakemake.log[0]) as logger:
    config = snakemake.params.realism
    frames = int(config["sample_frames"])
    synthetic = [measure_path(path, frames) for path in snakemake.input.stores]
    clean = [measure_path(path, frames) for path in snakemake.input.clean]
    size = FrameStore(snakemake.input.stores[0]).size
    table, notes = comparison_table(synthetic, clean, config, size)
    logger.info("sensor realism:\n%s", table.to_string(index=False))
    write_table(
        table,
        snakemake.output.csv,
        snakemake.output.md,
        title="Sensor realism: synthetic frames against real Kinect frames",
        notes=notes,
    )
