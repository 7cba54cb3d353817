# SLURM profile (snakemake-executor-plugin-slurm): every job is one sbatch submission.
#   snakemake -j 200 --profile workflow/profiles/slurm all --config 'overrides=["experiment=paper_full"]'
# Run it from a login node (in tmux/screen): Snakemake stays up and submits/polls jobs.
# Rules declare what one job needs (mem_mb, runtime in minutes, threads, gpu=1 for SegNet
# training/evaluation); this file holds the SITE settings only. Edit the lines marked SITE.
executor: slurm
jobs: 200                      # jobs queued or running at once
latency-wait: 60               # seconds to wait for outputs to appear on the shared file system
retries: 1                     # resubmit a failed job once (node failures, preemption)
rerun-incomplete: true
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
show-failed-logs: true
keep-going: true               # independent sequences go on when one fails
local-cores: 2                 # aggregate/plot rules in `localrules` run on the submit host
slurm-logdir: results/logs/slurm   # sbatch stdout/stderr per job (kept on failure)

default-resources:
  slurm_account: "SITE_ACCOUNT"      # SITE: your project / account (sacctmgr show assoc user=$USER)
  slurm_partition: "SITE_CPU"        # SITE: CPU partition
  mem_mb: 2000                       # rules override these; here only for rules that do not
  runtime: 30                        # minutes
  cpus_per_task: 1

set-resources:
  # GPU rules: the rules say gpu=1 (the plugin submits --gpus=1); only the partition is site-specific.
  segnet_train:
    slurm_partition: "SITE_GPU"      # SITE: GPU partition
  segnet_evaluate:
    slurm_partition: "SITE_GPU"      # SITE: GPU partition
  # Sites that want GRES instead of --gpus: add `gres: "gpu:1"` here and remove gpu from the
  # rule via `set-resources: {segnet_train: {gpu: 0}}` (the plugin forbids --gres in slurm_extra).
  # Anything else sbatch needs (QoS, constraints) goes to slurm_extra, e.g.
  #   slurm_extra: "'--qos=normal --constraint=avx2'"

