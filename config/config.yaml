# The study: what the pipeline computes. Threads and resources come from the workflow profile
# (workflow/profiles/default/config.yaml) or the command line.
# Every key is described in config/schema.yaml.

model:
  series_benchmark:
    tau_min: 1.0e-12
    tau_max: 1.0e+3
    n_error_points: 400
    timing_array_size: 1000000
    naive_terms: [10, 100, 1000, 10000, 100000]
    repeats: 3
    max_timing_seconds: 1.0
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
    robust: none
  figures:
    dpi: 150

gas:
  fluid_density: 1.205
  viscosity: 1.81e-5
  gravity: 9.81
  superficial_velocity: 20.0
  grid:
    cells_across: 8
    axial_cells: 50
  cfl: 0.8
  pressure_rtol: 1.0e-8
  pressure_maxiter: 200
  coupling:
    interval: 50
    hold: drag
  benchmark:
    poiseuille:
      pipe_diameter: 0.04
      cells_across: [8, 12, 16, 24, 32]
      superficial_velocity: 0.01
      steady_tolerance: 1.0e-8
    coupled:
      pipe_length: 1.0
      particles: 1000
      particle_diameter: 2.8e-3
      particle_density: 1000.0
      particle_speed: 12.75
      steps: 200

dem:
  scene:
    n_particles: 1000
    diameter: 2.8e-3
    density: 1000.0
    pipe_diameter: 0.04
    pipe_length: 1.0
    stiffness_normal: 1000.0
    stiffness_tangential: 285.7142857142857
    friction: 0.3
    cohesion: 0.0
    restitution_pp: 0.3
    restitution_pw: 0.3
    tangential_damping_ratio: 0.5
    time_step: 1.0e-5
    gravity: [0.0, 0.0, -9.81]
    skin: 2.8e-3
    overlap_limit: 0.25
    seed: 20051030
    velocity_mean: [0.0, 0.0, 10.0]
    velocity_spread: [1.0, 1.0, 1.0]
  benchmark:
    particles: [1000, 10000, 100000]
    threads: [1, 2]
    steps: 20000
    timed_steps: 1000
    timed_particle_steps: 10000000
    sort_every: 500
    accuracy:
      restitutions: [0.06, 0.3, 0.4, 0.9]
      dt_fractions: [0.05, 0.02, 0.01, 0.005]
      box_particles: 60
      box_contact_times: 400
  contact:
    coulomb_normal: elastic
    sliding_force: spring_and_dashpot
    lever_arm: radius
    force_velocity: predicted
    contact_onset: resolved
    law: linear
    hertz:
      material: polystyrene
      modulus_reduction: 100.0
      design_impact_speed: 30.0
  materials:
    - name: polystyrene
      young_modulus: 3.0e+9
      poisson_ratio: 0.33
      source: >-
        Callister & Rethwisch, Materials Science and Engineering (Wiley), App. B: E 2.28-3.28
        GPa, nu 0.33; density 1040-1050 kg/m^3, the polymer bead nearest the density of the paper (1000)
    - name: soda_lime_glass
      young_modulus: 6.9e+10
      poisson_ratio: 0.23
      source: Callister & Rethwisch, Materials Science and Engineering (Wiley), App. B
    - name: alumina
      young_modulus: 3.8e+11
      poisson_ratio: 0.22
      source: Callister & Rethwisch, Materials Science and Engineering (Wiley), App. B (99.9 %)
  crosscheck:
    duration: 0.2
    record_interval: 5.0e-3
    replicas: 4
    perturbation: 1.0e-6
  pile:
    body_force: 490.5
    insertion_length: 0.04
    settle_time: 0.06
    timed_steps: 10000
    repeats: 5

conveying:
  restitutions: [0.06, 0.3, 0.4]
  seeds: [20051030, 20051031, 20051032]
  half_time_step: true
  development:
    duration: 5.0
    record_interval: 0.01
    checkpoint_interval: 0.5
    developed_window: 0.5
    developed_tolerance: 0.02
    radial_bins: 8
  benchmark:
    seed: 1
    cost_duration: 0.2
    threads: [1, 2]
    error_duration: 0.2
    grids: [[12, 100], [8, 50], [6, 25]]
    intervals: [25, 50]

bend:
  duration: 0.2
  transits: 1.5
  max_duration: 1.0
  record_interval: 1.0e-3
  snapshot_interval: 5.0e-3
  chunk_interval: 1.0e-3
  gas_time_step: 2.0e-4
  overlap_limit: 0.9
  impacts: walls_and_particles
  comparison_impacts: walls
  comparison_seeds: first_seed
  fragments: fines
  pieces:
    min_diameter: 5.0e-4
    growth_time: 5.0e-3
  ghadiri:
    chipping_speed: 4.0
    fragmentation_speed: 13.0
    coefficient: 2.0e-4
  near_wall_distance: 0.05
  histogram:
    speed_max: 60.0
    bins: 120
  fit:
    models: [diffusion, gwyn, first-order, free-plateau]
    confidence: 0.95
    profile_threshold: 0.25
    robust: none
    rise_fraction: 0.9
    short_time_fraction: 0.5
    sieve_size: 0.5
    snapshot_times: [0.01, 0.05, 0.2]
  figures:
    dpi: 150

sweep:
  velocities: [14.0, 16.0, 18.0, 20.0]
  restitutions: [0.06, 0.3, 0.4, 0.6, 0.9]
  seeds: [20051030, 20051031, 20051032]
  figures:
    dpi: 150

stability:
  scale: full
  figures:
    dpi: 150

realism:
  velocity: 20.0
  restitutions: [0.06, 0.3, 0.4]
  seeds: [20051030, 20051031, 20051032]
  stiffnesses: [1.0e+3, 1.0e+4, 1.0e+5, 1.0e+6]
  hertz: true
  developed_stiffnesses: [1.0e+5]
  sweep:
    stiffness: 1.0e+5
    velocities: [20.0, 25.0, 30.0]
    restitutions: [0.06, 0.3, 0.4]
    seeds: [20051030, 20051031, 20051032]
  figures:
    dpi: 150
