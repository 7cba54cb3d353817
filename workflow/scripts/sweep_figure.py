"""Rule sweep_figure: global accuracy / mean IoU against the swept parameter, per method."""

import pandas as pd

from labelprop.figures.sweep import sweep_figure
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    parameter = snakemake.wildcards.parameter
    summary = pd.read_csv(snakemake.input[0])
    sweep_figure(summary, parameter, snakemake.params.label, snakemake.output[0], log_x=parameter == "potts")
