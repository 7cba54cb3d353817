# download: fetch public sequences into dataset.root when they are missing (SUN3D sequences by
# name, NYU's labelled file). `snakemake -j1 download` fetches everything the experiment
# names; ingest asks for its source through source_input(), so a missing SUN3D sequence is
# fetched first. NYU raw scenes come in multi-scene archives: download those by hand.


if DATASET == "sun3d" and DATASET_ROOT:

    rule fetch_sun3d:
        output:
            directory(download_dir()),
        params:
            dataset=stage_params("dataset"),
            what="sun3d",
        log:
            log_file("download", "{sequence}"),
        benchmark:
            bench_file("download", "{sequence}")
        resources:
            mem_mb=500,
            runtime=240,
        script:
            "../scripts/download.py"


if DATASET == "nyu" and CFG["dataset"].get("nyu_labeled_mat"):

    rule fetch_nyu_labeled:
        output:
            CFG["dataset"]["nyu_labeled_mat"],
        params:
            dataset=stage_params("dataset"),
            what="nyu",
        log:
            log_file("download", "nyu_labeled"),
        benchmark:
            bench_file("download", "nyu_labeled")
        resources:
            mem_mb=500,
            runtime=240,
        script:
            "../scripts/download.py"


rule download:
    input:
        [s for seq in SEQUENCES for s in source_input(seq)],
