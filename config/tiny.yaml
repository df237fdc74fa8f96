# The tiny study: config/config.yaml shrunk to a size that runs in minutes on two cores, with
# every stage still exercised. Snakemake merges it over the shipped config:
#   snakemake --cores 2 all sweep docs --configfile config/tiny.yaml   (targets first: the option
#   takes several files)
# The tests run the pipeline at this size (tests/workflow/workflow_copies.py), and the docs'
# figures in CI come from it. Its numbers are not the study's: 100 particles, 0.02 s.
model:
  series_benchmark:
    n_error_points: 30
    timing_array_size: 5000
    naive_terms: [10, 100]
    repeats: 1
    max_timing_seconds: 0.05
  pde_verification:
    space_points: [21, 41, 81]
gas:
  grid: {axial_cells: 10}
  benchmark:
    poiseuille:
      cells_across: [6, 8, 10]
      steady_tolerance: 1.0e-06
    coupled: {pipe_length: 0.2, particles: 100, steps: 5}
dem:
  scene: {n_particles: 100, pipe_length: 0.2}
  benchmark:
    particles: [100]
    threads: [1]
    steps: 200
    timed_steps: 50
    timed_particle_steps: 5000
    accuracy:
      restitutions: [0.3]
      dt_fractions: [0.05, 0.02]
      box_particles: 60
      box_contact_times: 20
conveying:
  restitutions: [0.3]
  seeds: [1]
  half_time_step: false
  development: {duration: 0.02, checkpoint_interval: 0.01}
  benchmark:
    cost_duration: 0.005
    threads: [1]
    error_duration: 0.005
    grids:
    - [8, 10]
    - [6, 5]
    intervals: [25, 50]
bend: {duration: 0.01, record_interval: 0.002}
sweep:
  velocities: [20.0, 25.0]
  restitutions: [0.3, 0.6]
  seeds: [1]
