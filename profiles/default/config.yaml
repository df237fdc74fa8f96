# The workflow profile: how the pipeline runs on a machine (threads, memory, time), apart from
# what it computes (config/config.yaml, the study). Snakemake reads this file by itself for the
# Snakefile beside profiles/ (`snakemake --cores 2`; `--workflow-profile none` leaves it out);
# `--set-threads` / `--set-resources` on the command line override it. Keeping it out of the
# config means a change of machine reruns nothing: the config's keys reach the rules' params,
# and a changed param reruns its rule.
#
# runtime in minutes, mem_mb in MB: generous bounds from the runs of the full pipeline on two
# cores (a development run 45-75 s, a bend 20-45 s, the DEM benchmark 60-95 s).
default-resources:
  mem_mb: 1000
  runtime: 10

# The two benchmarks that time 1 and 2 threads take both cores, so that no job runs beside them.
set-threads:
  dem_benchmark: 2
  coupled_benchmark: 2

set-resources:
  develop:
    mem_mb: 2000
    runtime: 30
  bend:
    mem_mb: 2000
    runtime: 20
  sweep_summary:
    mem_mb: 4000
    runtime: 20
  dem_benchmark:
    mem_mb: 4000
    runtime: 30
  dem_benchmark_develop:
    mem_mb: 2000
    runtime: 20
  coupled_benchmark:
    mem_mb: 2000
    runtime: 30
  gas_benchmark:
    runtime: 20
  series_benchmark:
    runtime: 20
