# The workflow profile: how the pipeline runs on a machine (threads, memory, time), apart from
# what it computes (config/config.yaml, the study). Snakemake reads this file by itself for the
# Snakefile beside profiles/ (`snakemake --cores 2`; `--workflow-profile none` leaves it out);
# `--set-threads` / `--set-resources` on the command line override it. Keeping it out of the
# config means a change of machine reruns nothing: the config's keys reach the rules' params,
# and a changed param reruns its rule.
#
# runtime in minutes, mem_mb in MB, for every executor (the local one and profiles/slurm/):
# the set-resources below are `python scripts/profile_resources.py results/benchmarks/rules
# --min-memory 500` over the benchmark: files of a full run of the study and the sweep on a
# two-core machine (2026-12-16; the stability atlas and the cross-check from their own runs): the largest wall time x 3 (at least 5 min), the largest
# resident memory x 2 (at least 500 MB). Rerun it after a change that makes a rule slower.
default-resources:
  mem_mb: 1000
  runtime: 10

# The two benchmarks that time 1 and 2 threads, and the pile's against LIGGGHTS, take both
# cores, so that no job runs beside them.
set-threads:
  dem_benchmark: 2
  coupled_benchmark: 2
  dem_pile_benchmark: 2

set-resources:
  bend:  # measured: 66 job(s), at most 28 s, 272 MB
    runtime: 5
    mem_mb: 600
  bend_contact:  # measured: 45 job(s), at most 431 s, 302 MB (the realism stage, 2026-12-22)
    runtime: 22
    mem_mb: 700
  coupled_benchmark:  # measured: 1 job(s), at most 19 s, 231 MB
    runtime: 5
    mem_mb: 500
  crosscheck_liggghts:  # measured: 1 job(s), at most 33 s, 210 MB
    runtime: 5
    mem_mb: 500
  crosscheck_liggghts_hertz:  # measured: 1 job(s), at most 72 s, 211 MB
    runtime: 5
    mem_mb: 500
  dem_benchmark:  # measured: 1 job(s), at most 58 s, 447 MB
    runtime: 5
    mem_mb: 900
  dem_pile_benchmark:  # measured: 1 job(s), at most 48 s, 269 MB (its own run, 2026-12-25)
    runtime: 5
    mem_mb: 600
  dem_benchmark_develop:  # measured: 3 job(s), at most 92 s, 275 MB
    runtime: 5
    mem_mb: 600
  develop:  # measured: 60 job(s), at most 70 s, 243 MB
    runtime: 5
    mem_mb: 500
  develop_contact:  # measured: 9 job(s), at most 596 s, 245 MB (U = 20 m/s, k_n = 1e5 N/m); sweep_stiff's 18 at U = 25-30 m/s: at most 375 s, 351 MB
    runtime: 30
    mem_mb: 710
  docs:  # measured: 1 job(s), 105 s, 690 MB (the tiny study's site, tutorials executed, 2026-12-22)
    runtime: 6
    mem_mb: 1380
  fit_bend:  # measured: 1 job(s), at most 10 s, 294 MB
    runtime: 5
    mem_mb: 600
  gas_benchmark:  # measured: 1 job(s), at most 44 s, 237 MB
    runtime: 5
    mem_mb: 500
  literature_fit:  # measured: 1 job(s), at most 4 s, 288 MB
    runtime: 5
    mem_mb: 600
  pde_verification:  # measured: 1 job(s), at most 10 s, 227 MB
    runtime: 5
    mem_mb: 500
  realism_summary:  # measured: 1 job(s), at most 16 s, 484 MB
    runtime: 5
    mem_mb: 1000
  series_benchmark:  # measured: 1 job(s), at most 16 s, 251 MB
    runtime: 5
    mem_mb: 600
  stability_atlas:  # measured: 6 job(s), at most 144 s, 285 MB
    runtime: 8
    mem_mb: 600
  stiff_sweep_summary:  # not measured: sweep_summary's (the same verb on fewer runs)
    runtime: 5
    mem_mb: 700
  sweep_summary:  # measured: 1 job(s), at most 44 s, 344 MB
    runtime: 5
    mem_mb: 700
