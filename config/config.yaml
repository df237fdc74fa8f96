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

literature:
  metadata_dir: data/literature
  series:
    - nacl_shear_41kpa
    - molecular_sieve_shear_41kpa
    - silica_shear_25kpa
    - silica_shear_50kpa
    - silica_shear_100kpa
    - silica_shear_200kpa
    - soda_glass_fluidized_1p1umf
    - soda_glass_fluidized_1p2umf
    - soda_glass_fluidized_1p3umf
    - lime_cfb_2ms
    - lime_cfb_4ms
  reported_points: 60
  fit:
    models: [diffusion, gwyn, first-order]
    confidence: 0.95
    profile_threshold: 0.25
  figures:
    dpi: 150
