# summary: the headline rows of every table `all` builds, with the config and git commit they
# came from, in results/summary.md (`make docs` copies it into the README's results block).
# Included last, so ALL_TARGETS already lists the tables of every other stage file.

import re as _summary_re

from labelprop.summary import key_settings as _key_settings

_SUMMARY_TABLE = _summary_re.compile(_summary_re.escape(f"{RESULTS}/tables/") + r"([^/]+)\.csv$")
SUMMARY_TABLES = sorted({m.group(1) for m in map(_SUMMARY_TABLE.match, ALL_TARGETS) if m})


rule summary:
    input:
        csv=[f"{RESULTS}/tables/{stem}.csv" for stem in SUMMARY_TABLES],
        md=[f"{RESULTS}/tables/{stem}.md" for stem in SUMMARY_TABLES if f"{RESULTS}/tables/{stem}.md" in ALL_TARGETS],
    output:
        f"{RESULTS}/summary.md",
    params:
        experiment=CFG["experiment"]["name"],
        overrides=OVERRIDES,
        sequences=SEQUENCES,
        threads=THREADS or None,
        # only the settings the page prints: the whole config would rerun it on every edit
        settings=_key_settings(CFG),
    log:
        log_file("summary", "summary"),
    benchmark:
        bench_file("summary", "summary")
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/summary.py"


ALL_TARGETS += [f"{RESULTS}/summary.md"]
