# speed: where the run's time went, from every job's benchmark file (labelprop.studies.speed), in
# results/benchmarks/speed.{csv,md} and the report. It waits for every other target of `all`,
# so it reads the benchmark files of the whole run. Timings vary from run to run, so this table
# stays out of results/tables/ (whose tables two runs reproduce byte for byte).


rule speed_table:
    input:
        lambda w: report_targets() + [summary_file()],
    output:
        csv=speed_files()["csv"],
        md=speed_files()["md"],
        sentence=speed_files()["sentence"],
        html=report(speed_files()["html"], caption="../report/speed.rst", category="Speed",
                    subcategory="Time and memory per stage"),
    log:
        log_file("speed", "speed_table"),
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/speed_table.py"
