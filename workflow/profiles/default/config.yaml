# Local defaults (used by `make reproduce`; pass `--workflow-profile workflow/profiles/default`
# when calling snakemake by hand to get the same behaviour).
cores: 2
# Snakemake's default ILP scheduler solves a CBC problem (a subprocess) at every scheduling
# round: in a full run that took a quarter of a core for the whole run. Greedy selection costs
# nothing and, on a few cores, fills them as well.
scheduler: greedy
printshellcmds: true
show-failed-logs: true
# A run killed mid-way (kill -9, power loss) resumes with the same command after `snakemake --unlock`:
# outputs of the jobs that were running are rebuilt, finished ones kept (docs/reproducibility.md).
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
default-resources:
  mem_mb: 2000
  runtime: 30
