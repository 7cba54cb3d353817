"""The `labelprop` command: label one's own RGB-D video from ingest to export.

    labelprop ingest folder ~/rec kitchen     # the recording into the frame store + an experiment
    labelprop suggest kitchen --budget 5      # which frames to annotate: LabelMe files to fill in
    labelprop run kitchen                     # import the annotations, propagate (the workflow)
    labelprop review kitchen                  # the review page in the browser
    labelprop export kitchen --format png     # png | labelme | ply

One module per subcommand, named after it (cli.ingest drives datasets.ingest, cli.poses the poses
stage: the same concept one layer up); `project` says where each sequence's files live, `workflow`
runs the Snakemake workflow for them, and `rollback` puts the working folder back as it was when
an ingest fails.
"""
