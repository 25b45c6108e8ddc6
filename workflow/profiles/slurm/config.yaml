# Cluster execution: snakemake --workflow-profile workflow/profiles/slurm
# Each rule declares threads, mem_mb and runtime (minutes) from config/config.yaml; the
# DSMC `reference` set (--config dsmc_set=reference) asks for 16 cores and 12 h.
executor: slurm
jobs: 50
default-resources:
  mem_mb: 2000
  runtime: 30
  # slurm_partition: <partition>    # site specific
  # slurm_account: <account>
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
latency-wait: 60         # shared file systems are slow to show new files
retries: 1
