# viewer: the review page of each propagated sequence (labelprop.viewer), one self-contained
# HTML file that the report links to (category Review) and `labelprop review` also builds.


rule viewer:
    input:
        store=lambda w: store_dir(w.sequence),
        propagated=lambda w: ours_dir(w.sequence),
    output:
        report(viewer_page(), category="Review", subcategory="Review pages",
               labels={"sequence": "{sequence}"}),
    params:
        classes=lambda w: class_set_for(w.sequence),
        unseen=stage_params("user_labels")["unseen"],  # what the page shows where no keyframe evidence reaches
    log:
        log_file("viewer", "{sequence}"),
    benchmark:
        bench_file("viewer", "{sequence}")
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/viewer.py"
