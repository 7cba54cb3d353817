"""Rule robustness_figure: mean IoU against each robustness axis, per method and protocol."""

import pandas as pd

from labelprop.figures.robustness import robustness_figure
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    robustness_figure(pd.read_csv(snakemake.input[0]), snakemake.output[0])
