# speed: where the run's time went, from every job's benchmark file (labelprop.speed), in
# results/benchmarks/speed.{csv,md} and the report. Included after summary: it waits for every
# other target, so it reads the benchmark files of the whole run. Timings vary from run to run,
# so this table stays out of results/tables/ (whose tables two runs reproduce byte for byte).

SPEED_TABLE = f"{RESULTS}/benchmarks/speed"


rule speed_table:
    input:
        list(ALL_TARGETS),
    output:
        csv=f"{SPEED_TABLE}.csv",
        md=f"{SPEED_TABLE}.md",
        sentence=f"{RESULTS}/benchmarks/speed_summary.md",
        html=report(f"{RESULTS}/report/speed.html", caption="../report/speed.rst", category="Speed",
                    subcategory="Time and memory per stage"),
    log:
        log_file("speed", "speed_table"),
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/speed_table.py"


ALL_TARGETS += [f"{SPEED_TABLE}.csv", f"{SPEED_TABLE}.md", f"{RESULTS}/benchmarks/speed_summary.md", f"{RESULTS}/report/speed.html"]
