# Local defaults (used by `make reproduce`; pass `--workflow-profile workflow/profiles/default`
# when calling snakemake by hand to get the same behaviour).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
default-resources:
  mem_mb: 2000
  runtime: 30
