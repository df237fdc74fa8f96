# The study: what the pipeline computes. Threads and resources come from the command line.
# Every key is described in config/schema.yaml.

model:
  series_benchmark:
    tau_min: 1.0e-12
    tau_max: 1.0e+3
    n_error_points: 400
    timing_array_size: 1000000
    naive_terms: [10, 100, 1000, 10000, 100000]
    repeats: 3
    max_timing_seconds: 5.0
  pde_verification:
    tau_end: 0.1
    space_points: [41, 81, 161, 321, 641]
    courant_cn: 0.25
    lambda_ftcs: 0.4
    rannacher_steps: 4
  model_limits:
    tau_min: 1.0e-8
    tau_max: 1.0e+2
