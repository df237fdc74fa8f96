# Snakemake's SLURM executor (snakemake-executor-plugin-slurm): every job of the pipeline an
# sbatch job. `snakemake --profile profiles/slurm sweep` from the project root; README, "On a
# SLURM cluster". Each job's runtime, mem_mb and threads (= cpus_per_task) come from the
# workflow profile profiles/default/config.yaml (Snakemake reads it as well, and it takes
# precedence over this file), measured from the rules' benchmark: files; this file holds only
# how the jobs reach the cluster.
executor: slurm
# jobs queued or running at once
jobs: 100
# a cluster's shared file system may show a job's outputs to the submitting node late
latency-wait: 60
# keep every job's SLURM log (.snakemake/slurm_logs/rule_<rule>/<wildcards>/<jobid>.log): the record
# of which SLURM job built which file
slurm-keep-successful-logs: true
# a job that failed on a bad node is tried once more
retries: 1
