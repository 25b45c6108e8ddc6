# Local execution: snakemake --workflow-profile workflow/profiles/default
cores: 2
rerun-incomplete: true   # outputs of a killed job are rebuilt, never trusted
printshellcmds: true
show-failed-logs: true
latency-wait: 5
