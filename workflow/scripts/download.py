"""Rule fetch: download one public sequence (SUN3D) or NYU's labelled file into dataset.root."""

from labelprop.datasets.download import fetch_nyu_labeled, fetch_sun3d
from labelprop.logs import log_to

with log_to(snakemake.log[0]):
    dataset = snakemake.params.dataset
    if snakemake.params.what == "sun3d":
        fetch_sun3d(
            dataset["download_url"], snakemake.wildcards.sequence, snakemake.output[0], dataset["download_timeout_s"]
        )
    else:
        fetch_nyu_labeled(dataset["download_url"], snakemake.output[0], dataset["download_timeout_s"])
