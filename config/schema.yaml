$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of the attrition study pipeline (a reproduction of Lim & Wang 2005). Every key
  is validated before any rule runs.
type: object
additionalProperties: false
required: [model, literature, gas, dem, conveying, bend, sweep, stability]
properties:
  model:
    description: The diffusion model of Eqs. 1-3, its exact evaluation and its verification.
    type: object
    additionalProperties: false
    required: [series_benchmark, pde_verification, model_limits]
    properties:
      series_benchmark:
        description: >-
          Run time against maximum relative error, the paper's truncated Eq. 3 sum against the
          exact evaluator (attrition.model.attrited_fraction).
        type: object
        additionalProperties: false
        required: [tau_min, tau_max, n_error_points, timing_array_size, naive_terms, repeats,
                   max_timing_seconds]
        properties:
          tau_min:
            description: Smallest dimensionless time D*t of the range over which errors are measured.
            units: "1"
            type: number
            exclusiveMinimum: 0
          tau_max:
            description: Largest dimensionless time D*t of the error range.
            units: "1"
            type: number
            exclusiveMinimum: 0
          n_error_points:
            description: >-
              Log-spaced D*t values at which each method is compared with the 40-digit mpmath
              reference.
            units: "1"
            type: integer
            minimum: 2
          timing_array_size:
            description: Elements of the log-spaced D*t array on which each method is timed.
            units: "1"
            type: integer
            minimum: 1
          naive_terms:
            description: Numbers of terms (n = 1..N of Eq. 3) of the truncated sums benchmarked.
            units: "1"
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          repeats:
            description: Timings per method; the fastest is reported (the least disturbed run).
            units: "1"
            type: integer
            minimum: 1
          max_timing_seconds:
            description: >-
              Budget per timing of a truncated sum; a sum too slow for the full array is timed
              on a leading slice of it and reported per element (the slice size is recorded).
            units: "s"
            type: number
            exclusiveMinimum: 0
      pde_verification:
        description: >-
          Finite-difference solution of Eq. 1 (attrition.pde) against the exact Eqs. 2-3 as the
          grid and time step shrink together.
        type: object
        additionalProperties: false
        required: [tau_end, space_points, courant_cn, lambda_ftcs, rannacher_steps]
        properties:
          tau_end:
            description: Dimensionless time D*t at which the errors are measured.
            units: "1"
            type: number
            exclusiveMinimum: 0
          space_points:
            description: Grid sizes (nodes including both boundaries) of the refinement study.
            units: "1"
            type: array
            minItems: 3
            items: {type: integer, minimum: 3}
          courant_cn:
            description: >-
              Crank-Nicolson time step as a multiple of the grid spacing, D*dt = c*dx, so that
              time and space errors shrink together at second order.
            units: "1"
            type: number
            exclusiveMinimum: 0
          lambda_ftcs:
            description: >-
              FTCS diffusion number D*dt/dx^2 (must not exceed its stability limit 1/2); fixed
              while refining, so its first-order time error falls as dx^2.
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
          rannacher_steps:
            description: >-
              Backward-Euler half steps that start Crank-Nicolson (Rannacher 1984), damping the
              oscillations that the discontinuous start W(x, 0) = 0, W(1, 0) = 1 excites.
            units: "1"
            type: integer
            minimum: 0
      model_limits:
        description: Range of D*t drawn in the figure of W' with its two limits.
        type: object
        additionalProperties: false
        required: [tau_min, tau_max]
        properties:
          tau_min:
            description: Smallest D*t drawn.
            units: "1"
            type: number
            exclusiveMinimum: 0
          tau_max:
            description: Largest D*t drawn.
            units: "1"
            type: number
            exclusiveMinimum: 0
  literature:
    description: >-
      The literature series of Lim & Wang (2005), Figs. 1-2: metadata records, digitised points
      (where they exist), fits of Eq. 3, Gwyn and first-order kinetics, and their figures.
    type: object
    additionalProperties: false
    required: [metadata_dir, series, reported_points, fit, figures]
    properties:
      metadata_dir:
        description: Folder of the metadata records <id>.yaml and their digitised CSVs <id>.csv.
        type: string
        minLength: 1
      series:
        description: >-
          Ids of the series to process (one record <metadata_dir>/<id>.yaml each); the eleven
          series of the paper's Figs. 1-2.
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[a-z0-9_]+$"}
      reported_points:
        description: >-
          Equally spaced times (window ends included) at which a series without digitised
          points samples the paper's reported curve, Eq. 3 at the reported D.
        units: "1"
        type: integer
        minimum: 3
      fit:
        description: The least-squares fits (attrition.fitting).
        type: object
        additionalProperties: false
        required: [models, confidence, profile_threshold, robust]
        properties:
          models:
            description: Models fitted to every series.
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [diffusion, gwyn, first-order]}
          confidence:
            description: Confidence level of the parameter intervals.
            units: "1"
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
          profile_threshold:
            description: >-
              Relative half-width of the covariance interval above which the curvature counts
              as poor and the profile likelihood gives the interval instead (one-parameter fits:
              attrition.fitting.intervals.profile_interval; others: lmfit's conf_interval).
            units: "1"
            type: number
            exclusiveMinimum: 0
          robust:
            description: >-
              none: least squares over every point (the default). outlier-test: least squares,
              then a Bonferroni test (level 0.01) of the largest externally studentized residual;
              a point it names is left out, the fit redone without it and the point named in
              the fit's warning (at most one point per fit). bisquare: Tukey's bisquare
              M-estimate (tuning constant 4.685, MAD scale) by iteratively reweighted least
              squares; points are weighed less the farther out they lie, and those of weight 0
              are left out and named (any number of points per fit).
            type: string
            enum: [none, outlier-test, bisquare]
      figures:
        description: Figures 1, 2 and the Gwyn comparison.
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG figures.
            units: "inch-1"
            type: integer
            minimum: 50
  gas:
    description: >-
      The gas phase (Eqs. 15-16, attrition.gas) and its coupling to the particles (Eqs. 10-14,
      attrition.coupling): air at room conditions in the periodic vertical pipe of the paper.
    type: object
    additionalProperties: false
    required: [fluid_density, viscosity, gravity, superficial_velocity, grid, cfl, pressure_rtol,
               pressure_maxiter, coupling, benchmark]
    properties:
      fluid_density:
        description: Gas density rho_f (kg/m^3); air at 20 C and 1 atm, 1.205.
        units: "kg m-3"
        type: number
        exclusiveMinimum: 0
      viscosity:
        description: >-
          Gas dynamic viscosity mu_f (Pa s); air at 20 C, 1.81e-5. It is the mu_f of Eq. 14
          (printed there as u_c, a misprint).
        units: "Pa s"
        type: number
        exclusiveMinimum: 0
      gravity:
        description: Gravitational acceleration (m/s^2), acting along -z, the pipe axis.
        units: "m s-2"
        type: number
        minimum: 0
      superficial_velocity:
        description: >-
          Superficial gas velocity U_s (m/s: gas volume flow over the pipe cross-section) held
          by the flow-rate controller. The paper gives none. A 2.8 mm, 1000 kg/m^3 sphere settles
          in air at v_t = 7.25 m/s by Eqs. 10-14 (attrition.drag.terminal_velocity, weight =
          drag), so in dilute developed upflow particles travel near U_s - v_t. U_s = 20 m/s
          puts that at about 12.7 m/s, inside the chipping range of Eq. 19 (4-13 m/s) and near
          the 13 m/s onset of fragmentation (Eq. 20), so that the spread of impact speeds at the
          bend covers both mechanisms; it is also in the usual 15-30 m/s range of dilute-phase
          conveying of millimetre particles.
        units: "m s-1"
        type: number
        exclusiveMinimum: 0
      grid:
        description: >-
          The gas grid over the pipe (attrition.gas.grid): square cells across, a staircase of
          whole cells inside the circular wall with the no-slip wall at the true circle.
        type: object
        additionalProperties: false
        required: [cells_across, axial_cells]
        properties:
          cells_across:
            description: >-
              Cells over the pipe diameter; 8 gives 5 mm cells across the 40 mm pipe, 1.8
              particle diameters, so that a cell's porosity averages over several particles.
            units: "1"
            type: integer
            minimum: 3
          axial_cells:
            description: >-
              Cells along the pipe length; 50 gives 20 mm (7 particle diameters) along the 1 m
              pipe. The explicit gas step is limited by the axial CFL number (u_z dt / hz), so
              halving hz halves the gas step and doubles the cells: measured on one core with
              1000 moving particles, 8 x 50 cells cost 6.7 s of gas and coupling per simulated
              second at dt = 5e-4 s, 8 x 100 cells 20.6 s at 2.5e-4 s (attrition gas-benchmark
              times the configured grid). 50 keeps the 5 s development run near 35 s of gas.
            units: "1"
            type: integer
            minimum: 1
      cfl:
        description: >-
          Fraction of the explicit step's stability limit (advection CFL plus viscous) that a
          gas time step may use; a larger step is refused with a message naming the limit.
        units: "1"
        type: number
        exclusiveMinimum: 0
        maximum: 1
      pressure_rtol:
        description: Relative residual at which the conjugate-gradient pressure solve stops.
        units: "1"
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      pressure_maxiter:
        description: Iterations after which an unconverged pressure solve stops the run.
        units: "1"
        type: integer
        minimum: 1
      coupling:
        description: How particle and gas steps interleave (attrition.coupling).
        type: object
        additionalProperties: false
        required: [interval, hold]
        properties:
          interval:
            description: >-
              Particle (DEM) steps per gas step. 50 with the DEM's 1e-5 s step makes the gas
              step 5e-4 s, inside its CFL limit (about 8e-4 s at U_s = 20 m/s with 20 mm axial
              cells, 6.3e-4 s at cfl = 0.8; use 25 with 10 mm cells); a particle moves a third
              of an axial cell per gas step, and its drag response time (m / beta, about 0.5 s)
              spans a thousand gas steps.
            units: "1"
            type: integer
            minimum: 1
          hold:
            description: >-
              What is held between gas steps: 'drag' (the force) or 'beta' (the drag per unit
              slip and the gas velocity at each particle, the force following its velocity).
            enum: [drag, beta]
      benchmark:
        description: Verification and cost of the gas solver (attrition gas-benchmark).
        type: object
        additionalProperties: false
        required: [poiseuille, coupled]
        properties:
          poiseuille:
            description: >-
              Laminar flow in the empty periodic pipe against Poiseuille's solution as the grid
              is refined: errors of the pressure gradient and profile, fitted order, cost.
            type: object
            additionalProperties: false
            required: [pipe_diameter, cells_across, superficial_velocity, steady_tolerance]
            properties:
              pipe_diameter:
                description: Pipe diameter (m), of both benchmarks; the paper's 0.04.
                units: "m"
                type: number
                exclusiveMinimum: 0
              cells_across:
                description: Grids of the refinement (cells over the diameter).
                units: "1"
                type: array
                minItems: 2
                items: {type: integer, minimum: 3}
              superficial_velocity:
                description: >-
                  Mean gas velocity (m/s); 0.01 m/s in the 40 mm pipe is Re_D = 27, laminar.
                units: "m s-1"
                type: number
                exclusiveMinimum: 0
              steady_tolerance:
                description: >-
                  Estimated remaining distance to the steady state, relative to U_s, at which
                  a run stops.
                units: "1"
                type: number
                exclusiveMinimum: 0
          coupled:
            description: >-
              Time per gas step on the paper's grid with moving particles: porosity, drag,
              reaction and the gas step, timed apart.
            type: object
            additionalProperties: false
            required: [pipe_length, particles, particle_diameter, particle_density,
                       particle_speed, steps]
            properties:
              pipe_length:
                description: Pipe length (m); the paper's 1.0.
                units: "m"
                type: number
                exclusiveMinimum: 0
              particles:
                description: Number of particles; the paper's 1000.
                units: "1"
                type: integer
                minimum: 1
              particle_diameter:
                description: Particle diameter (m); the paper's 2.8 mm.
                units: "m"
                type: number
                exclusiveMinimum: 0
              particle_density:
                description: >-
                  Particle density (kg/m^3), 1000 (the paper gives none; the value used in the
                  superficial_velocity choice), for the terminal velocity reported.
                units: "kg m-3"
                type: number
                exclusiveMinimum: 0
              particle_speed:
                description: Axial speed of the moved particles (m/s), about U_s - v_t.
                units: "m s-1"
                type: number
              steps:
                description: Gas steps timed.
                units: "1"
                type: integer
                minimum: 1
  dem:
    description: >-
      The DEM engine (Eqs. 4-9, attrition.dem) and its benchmark: the paper's pipe of Fig. 3
      (1000 spheres of 2.8 mm in a vertical pipe 1.0 m long and 0.04 m across, periodic along
      it), with no gas.
    type: object
    additionalProperties: false
    required: [scene, benchmark]
    properties:
      scene:
        description: >-
          The benchmark scene. Values the paper gives are its own (number, diameter, pipe,
          restitution 0.3 of its Fig. 3 cases); the others are chosen here, each with its reason.
        type: object
        additionalProperties: false
        required: [n_particles, diameter, density, pipe_diameter, pipe_length, stiffness_normal,
                   stiffness_tangential, friction, cohesion, restitution_pp, restitution_pw,
                   tangential_damping_ratio, time_step, gravity, skin, overlap_limit, seed,
                   velocity_mean, velocity_spread]
        properties:
          n_particles:
            description: Spheres in the 1.0 m pipe (the paper's 1000); longer pipes keep N/L.
            units: "1"
            type: integer
            minimum: 1
          diameter:
            description: Sphere diameter (m), the paper's 2.8 mm.
            units: "m"
            type: number
            exclusiveMinimum: 0
          density:
            description: >-
              Solid density (kg/m^3). The paper gives none; 1000 is that of a polymer or porous
              catalyst bead of this size, and the value the gas stage uses too.
            units: "kg m-3"
            type: number
            exclusiveMinimum: 0
          pipe_diameter:
            description: Pipe diameter (m), the paper's 0.04.
            units: "m"
            type: number
            exclusiveMinimum: 0
          pipe_length:
            description: Pipe length (m) for n_particles, the paper's 1.0 (periodic along z).
            units: "m"
            type: number
            exclusiveMinimum: 0
          stiffness_normal:
            description: >-
              Normal spring k_n (N/m, Eq. 6). The paper gives none; 1000 N/m is the soft-sphere
              value of CFD-DEM of pneumatic conveying of mm beads (Tsuji et al. 1992 used about
              800 N/m): overlaps stay below 10 % of the radius at the ~1 m/s relative speeds of
              this flow, and the contact time (0.24 ms) spans 24 steps of 1e-5 s.
            units: "N m-1"
            type: number
            exclusiveMinimum: 0
          stiffness_tangential:
            description: >-
              Tangential spring k_t (N/m, Eq. 7): 2/7 k_n, which makes the tangential and normal
              oscillations of a solid sphere's contact equally fast (Schaefer et al. 1996).
            units: "N m-1"
            type: number
            exclusiveMinimum: 0
          friction:
            description: >-
              tan(phi) of the Coulomb rule under Eq. 9. The paper gives none; 0.3 is the
              usual value for glass or polymer beads against each other and steel.
            units: "1"
            type: number
            minimum: 0
          cohesion:
            description: Cohesion c (N) of the same rule; 0 for dry, free-flowing beads.
            units: "N"
            type: number
            minimum: 0
          restitution_pp:
            description: >-
              Particle-particle coefficient of restitution (one of the paper's 0.06, 0.3, 0.4).
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          restitution_pw:
            description: Particle-wall coefficient of restitution (same meaning, own dashpot).
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          tangential_damping_ratio:
            description: eta_t / eta_n (Eq. 9); one half, as the benchmark scene prescribes.
            units: "1"
            type: number
            minimum: 0
          time_step:
            description: >-
              Time step (s). 1e-5 s is t_c/24 for particle-particle and t_c/34 for particle-wall
              contacts at e = 0.3. The engine refuses a step above t_c min(1/10, 0.07/|ln e|)
              (stable, and the restitution within 1 %); a pipe run whose restitution needs a
              shorter step (e below 0.14 for the study's particles) takes the largest
              10 time_step / k the guard accepts (7.69e-6 s at e = 0.06), recorded in its file.
            units: "s"
            type: number
            exclusiveMinimum: 0
          gravity:
            description: Gravity vector (m/s^2), -9.81 along the pipe axis z.
            units: "m s-2"
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number}
          skin:
            description: >-
              Verlet skin (m); one diameter: the list is rebuilt about every 80 steps in this
              flow (the displacement is measured against the bulk velocity) and holds ~0.3 pairs
              per particle.
            units: "m"
            type: number
            exclusiveMinimum: 0
          overlap_limit:
            description: >-
              A run stops when an overlap exceeds this fraction of the radius. 0.25: with the
              soft k_n of 1000 N/m, the rare head-on collisions at the scene's largest relative
              speed (2 sqrt(3) m/s) reach 0.13 radii; a quarter radius means the time step or
              stiffness is wrong, not the flow.
            units: "1"
            type: number
            exclusiveMinimum: 0
          seed:
            description: Seed of the random insertion and initial velocities.
            units: "1"
            type: integer
            minimum: 0
          velocity_mean:
            description: Mean initial velocity (m/s), 10 m/s up the pipe.
            units: "m s-1"
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number}
          velocity_spread:
            description: Initial velocities are velocity_mean + U(-s, s) per component (m/s).
            units: "m s-1"
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number, minimum: 0}
      benchmark:
        description: >-
          Throughput (particle-steps per second) of the engine on the scene, and its cost
          against accuracy; written to results/benchmarks/dem_throughput.nc.
        type: object
        additionalProperties: false
        required: [particles, threads, steps, timed_steps, timed_particle_steps, sort_every,
                   accuracy]
        properties:
          particles:
            description: Particle counts; the pipe is lengthened to keep the solid fraction.
            units: "1"
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          threads:
            description: >-
              Numba thread counts whose throughput is timed: 1 runs the serial kernels, more
              run the per-particle pass on that many threads. The development runs each chunk
              of sort_every steps on the largest or on one, whichever was timed faster (on a
              machine shared with other jobs a threaded step can take several times a serial
              one; the state is the same bit for bit either way).
            units: "1"
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          steps:
            description: >-
              Development steps: each particle count is inserted once and stepped this many
              times before anything is timed, because the inserted flow is not the lasting one
              (particles reach the pipe wall and stay in contact: at 1e5 particles the rate
              halves over the first 15,000 steps as the fraction in wall contact rises from
              0.02 to 0.23, and settles by 15,000-20,000). 20000 steps (0.2 s) covers it. The
              development's own rate is reported too (development_rate).
            units: "1"
            type: integer
            minimum: 1
          timed_steps:
            description: >-
              Fewest steps of each timed window, run from (a copy of) the developed state at
              each thread count, and again on the serial kernels with cycle counters for the
              split. 1000 steps span about 15 neighbour-list builds and two sorts, so that
              their amortised cost is sampled.
            units: "1"
            type: integer
            minimum: 1
          timed_particle_steps:
            description: >-
              Fewest particle-steps of each timed window: a window has timed_steps steps or
              timed_particle_steps / N, whichever is more, so that a small N is timed over
              enough work, not over a few milliseconds of calls and list builds (1e7: 10,000
              steps at 1e3 particles, about a fifth of a second on one thread and some 90 list
              builds; at 1e4 and 1e5, timed_steps). Bounded because the threaded window takes
              as many steps, and on a busy machine a threaded step of few particles can cost a
              millisecond.
            units: "1"
            type: integer
            minimum: 1
          sort_every:
            description: >-
              Steps between reorderings of the particle arrays for memory locality
              (attrition.dem.ordering; near-wall particles first, then by cell along z), their
              cost counted in the loop time. Matters from 10^4 particles, whose arrays leave the
              cache.
            units: "1"
            type: integer
            minimum: 1
          accuracy:
            description: Restitution error and energy drift as the time step varies.
            type: object
            additionalProperties: false
            required: [restitutions, dt_fractions, box_particles, box_contact_times]
            properties:
              restitutions:
                description: Coefficients of restitution of the head-on particle-wall impacts.
                units: "1"
                type: array
                minItems: 1
                items: {type: number, exclusiveMinimum: 0, maximum: 1}
              dt_fractions:
                description: Time steps as fractions of the contact time t_c.
                units: "1"
                type: array
                minItems: 1
                items: {type: number, exclusiveMinimum: 0, maximum: 0.1}
              box_particles:
                description: Spheres in the elastic, frictionless periodic box (energy drift).
                units: "1"
                type: integer
                minimum: 2
              box_contact_times:
                description: Simulated time of each box run, in contact times.
                units: "1"
                type: number
                exclusiveMinimum: 0
      contact:
        description: >-
          The contact law: linear springs (the paper's, Eqs. 6-9, with dem.scene's stiffness)
          or Hertz-Mindlin (attrition.dem.hertz), and its choices (attrition.dem.contact), each
          a detail that other codes (LIGGGHTS 3.8 among them) write differently; the defaults
          are the paper's law that every result of the study uses. Read by the DEM stage
          (dem-benchmark), the LIGGGHTS cross-check (as the study's law), and the conveying and
          bend stages. Absent: the paper's law.
        type: object
        additionalProperties: false
        required: [coulomb_normal, sliding_force, lever_arm, force_velocity, contact_onset, law]
        properties:
          law:
            description: >-
              linear (the paper's spring-dashpot, k_n and k_t of dem.scene, dashpots from the
              restitution, Eqs. 6-9) or hertz (Hertz's normal force from Young's modulus and
              Poisson's ratio of dem.contact.hertz.material, Mindlin's tangential stiffness
              capped by Coulomb, and Tsuji's dashpots as LIGGGHTS's model hertz writes them;
              dem.scene.stiffness_* and tangential_damping_ratio are then not used).
            enum: [linear, hertz]
          hertz:
            description: >-
              The Hertz-Mindlin law's settings (read where law is hertz). The time-step guard
              takes the undamped Hertz contact time at design_impact_speed for the smallest
              particle, times min(1/10, 0.07/|ln e|), as for the linear law (restitution within
              0.4 % at that step for e = 0.06-0.9, tests/dem/test_hertz.py).
            type: object
            additionalProperties: false
            required: [material, modulus_reduction, design_impact_speed]
            properties:
              material:
                description: A name of dem.materials (the particles and the walls are of it).
                type: string
              modulus_reduction:
                description: >-
                  The factor Young's modulus is lowered by (DEM codes' reduced-modulus practice;
                  1 is the material's real modulus). The contact time grows as its 2/5 power,
                  the number of steps a contact needs falls with it.
                units: "1"
                type: number
                minimum: 1
              design_impact_speed:
                description: >-
                  The fastest impact (m/s) the time step must resolve; faster impacts are
                  shorter than the guard assumes. The sweep reaches 30 m/s gas velocity.
                units: "m s-1"
                type: number
                exclusiveMinimum: 0
          coulomb_normal:
            description: >-
              Normal force of the Coulomb bound tan(phi) |f| + c: elastic (k_n delta, Eq. 9's
              f_cn, the paper) or total (|k_n delta + eta_n delta_dot|, LIGGGHTS).
            enum: [elastic, total]
          sliding_force:
            description: >-
              What the bound caps: spring_and_dashpot (the whole tangential force, the spring
              reset so that spring and dashpot carry the bound) or spring (LIGGGHTS: the spring
              force is compared with the bound; sliding drops the dashpot and truncates the
              spring to carry the bound alone; sticking keeps spring plus dashpot uncapped).
            enum: [spring_and_dashpot, spring]
          lever_arm:
            description: >-
              Arm of the tangential force and of the spin in the slip velocity: radius (r) or
              less_half_overlap (r - delta/2, LIGGGHTS's contact radius, pairs and walls).
            enum: [radius, less_half_overlap]
          force_velocity:
            description: >-
              Velocity the dashpots and the tangential spring see: predicted (the second-order
              step-point prediction, attrition.dem.kernels) or half_step (v at the half step,
              as velocity Verlet codes such as LIGGGHTS evaluate forces).
            enum: [predicted, half_step]
          contact_onset:
            description: >-
              resolved (contact start and end resolved inside the kick window,
              attrition.dem.contact.window_overlap) or step (a contact is on exactly when the
              overlap at the step is positive, as in LIGGGHTS).
            enum: [resolved, step]
      materials:
        description: >-
          Materials of the Hertz-Mindlin law (dem.contact.hertz.material names one): Young's
          modulus and Poisson's ratio, each with its source. The particles keep dem.scene's
          density and size.
        type: array
        items:
          type: object
          additionalProperties: false
          required: [name, young_modulus, poisson_ratio, source]
          properties:
            name:
              description: The name dem.contact.hertz.material uses.
              type: string
            young_modulus:
              description: Young's modulus E (Pa) of the material.
              units: "Pa"
              type: number
              exclusiveMinimum: 0
            poisson_ratio:
              description: Poisson's ratio nu, in (-1, 0.5).
              units: "1"
              type: number
              exclusiveMinimum: -1
              exclusiveMaximum: 0.5
            source:
              description: >-
                Where the two values come from (no single quote: the rules pass the settings
                to the verbs inside single quotes).
              type: string
              pattern: "^[^']*$"
      crosscheck:
        description: >-
          This engine against LIGGGHTS 3.8 on the pipe scene of dem.scene without gas (the
          1000-particle insertion, the same initial state in both):
          `snakemake --cores 2 crosscheck` writes results/crosscheck/liggghts.nc and
          results/figures/crosscheck_liggghts.png (not part of the study's default target;
          needs the liggghts program, scripts/install_liggghts.sh).
        type: object
        additionalProperties: false
        required: [duration, record_interval, replicas, perturbation]
        properties:
          duration:
            description: Simulated time of each run (s); the issue's 0.2 s.
            units: "s"
            type: number
            exclusiveMinimum: 0
          record_interval:
            description: Time between recorded states (s), a whole number of time steps.
            units: "s"
            type: number
            exclusiveMinimum: 0
          replicas:
            description: >-
              Runs of each case: the first from the exact initial state, the others from it
              with the velocities perturbed (perturbation); their spread is the run-to-run
              spread a difference between the engines is judged against.
            units: "1"
            type: integer
            minimum: 1
          perturbation:
            description: >-
              Standard deviation (m/s) of the normal perturbation added to every velocity
              component of a replica after the first; 1e-6 m/s changes no statistic of the
              initial state, and the chaotic flow turns it into a different run.
            units: "m s-1"
            type: number
            exclusiveMinimum: 0
      pile:
        description: >-
          The bend's pile as a benchmark scene (attrition.dem.pile): the dem.scene particles
          packed by a body force against a wall closing the top of the paper's pipe, no gas,
          then each engine (this one on one thread, LIGGGHTS 3.8) timed over the same window
          from that same pile with LIGGGHTS's contact choices; `snakemake --cores 2
          pile_benchmark` writes results/benchmarks/pile.nc (not part of the study's default
          target; needs the liggghts program, scripts/install_liggghts.sh).
        type: object
        additionalProperties: false
        required: [body_force, insertion_length, settle_time, timed_steps, repeats]
        properties:
          body_force:
            description: >-
              Acceleration along +z (towards the top wall) that replaces gravity and packs the
              pile, standing in for the gas drag of the bend; 490.5 m/s^2 (50 g) packs the
              paper's particles to about 5 contacts each, particles and walls together.
            units: "m s-2"
            type: number
            exclusiveMinimum: 0
          insertion_length:
            description: >-
              Length of pipe below the top wall in which the particles are inserted at rest
              (random, no overlap); the shorter, the slower they reach the wall.
            units: "m"
            type: number
            exclusiveMinimum: 0
          settle_time:
            description: >-
              Simulated time the inserted particles are driven into the wall before the pile is
              taken as it stands (s); 0.06 s leaves the contacts per particle steady.
            units: "s"
            type: number
            exclusiveMinimum: 0
          timed_steps:
            description: Steps of each timed window, in either engine.
            units: "1"
            type: integer
            minimum: 1
          repeats:
            description: >-
              Timed windows of each engine, each from the same pile, the two engines in turn;
              their median is reported.
            units: "1"
            type: integer
            minimum: 1
  conveying:
    description: >-
      The paper's CFD-DEM of pneumatic conveying (the dem.scene particles in the gas of the gas
      section): one periodic development run per restitution coefficient and seed, the start of
      every bend experiment.
    type: object
    additionalProperties: false
    required: [restitutions, seeds, half_time_step, development, benchmark]
    properties:
      restitutions:
        description: >-
          Coefficients of restitution of the paper's Fig. 3 (0.06, 0.3, 0.4), each used for both
          particle-particle and particle-wall contacts (the paper gives one value per case).
        units: "1"
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      seeds:
        description: >-
          Seeds of the random insertion (positions and velocities); each gives one member of the
          ensemble whose spread is the uncertainty from initial conditions (at least 3).
        units: "1"
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
      half_time_step:
        description: >-
          Also bend the first seed's developed state of each restitution at half the DEM time
          step (same gas step): the same initial condition, so the change of D is the bend's
          numerical error.
        type: boolean
      development:
        description: The periodic development run (attrition.conveying.develop).
        type: object
        additionalProperties: false
        required: [duration, record_interval, checkpoint_interval, developed_window,
                   developed_tolerance, radial_bins]
        properties:
          duration:
            description: Simulated time of the development run, s (the paper runs 5 s).
            units: "s"
            type: number
            exclusiveMinimum: 0
          record_interval:
            description: Simulated time between diagnostic records, s.
            units: "s"
            type: number
            exclusiveMinimum: 0
          checkpoint_interval:
            description: >-
              Simulated time between checkpoints, s; a killed run resumes from the last one.
            units: "s"
            type: number
            exclusiveMinimum: 0
          developed_window:
            description: >-
              Length of each of the last two windows compared by the developed-flow criterion, s.
            units: "s"
            type: number
            exclusiveMinimum: 0
          developed_tolerance:
            description: >-
              Largest relative change of the mean solids velocity and pressure gradient between
              the two windows for the flow to count as developed.
            units: "1"
            type: number
            exclusiveMinimum: 0
          radial_bins:
            description: Equal-area annuli of the radial profiles recorded at the end.
            units: "1"
            type: integer
            minimum: 1
      benchmark:
        description: >-
          Cost and error of the coupled step (attrition.conveying_benchmark), written to
          results/benchmarks/coupled.nc; timings are measurements, never checks.
        type: object
        additionalProperties: false
        required: [seed, cost_duration, threads, error_duration, grids, intervals]
        properties:
          seed:
            description: Seed of the insertion every benchmark run starts from.
            units: "1"
            type: integer
            minimum: 0
          cost_duration:
            description: Simulated time of each timed run, s.
            units: "s"
            type: number
            exclusiveMinimum: 0
          threads:
            description: Numba thread counts at which the cost is measured.
            units: "1"
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          error_duration:
            description: Simulated window over which slip and pressure gradient are averaged, s.
            units: "s"
            type: number
            exclusiveMinimum: 0
          grids:
            description: >-
              Gas grids [cells across, cells along] compared; the first (finest) is the
              reference for the errors.
            units: "1"
            type: array
            minItems: 1
            items:
              type: array
              minItems: 2
              maxItems: 2
              items: {type: integer, minimum: 1}
          intervals:
            description: >-
              Coupling intervals (DEM steps per gas step) compared on the configured grid; the
              first is the reference's. Each must keep the gas step within its CFL limit.
            units: "1"
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
  bend:
    description: >-
      The bend experiment (attrition.bend): from each developed state a solid wall is imposed at
      the top of the pipe for the particles (the gas stays periodic), impacts chip or fragment
      particles by Eqs. 19-20, and W'(t) is fitted with Eq. 3 (results/bend/bend_*.nc,
      results/fits/bend.nc, Fig. 3).
    type: object
    additionalProperties: false
    required: [duration, transits, max_duration, record_interval, snapshot_interval,
               chunk_interval, gas_time_step,
               overlap_limit, impacts,
               comparison_impacts, comparison_seeds, fragments, pieces, ghadiri,
               near_wall_distance, histogram, fit, figures]
    properties:
      duration:
        description: >-
          Simulated time after the wall is imposed, s. Long enough for every impact that
          attrites: in this pipeline's runs (U = 20 m/s) every particle has joined the pile at
          the wall by about 0.15 s, after which W'(t) is flat (the last piece of any of 15 runs
          of 0.5 s formed at 0.150 s; counting wall impacts alone, W' levels off within 0.06 s).
          0.2 s: the headline D (D_rise) ends where W' reaches 90 % of its final value, so a
          longer run adds plateau only and changes no window-free estimate (it lowers the
          whole-run fit's D); each run records when its last piece formed (last_piece_time in
          the fits) to show it levelled off.
        units: "s"
        type: number
        exclusiveMinimum: 0
      transits:
        description: >-
          The bend lasts at least this many transits of the pipe (pipe_length over the developed
          state's mean axial solids velocity), if that is longer than duration: a slow flow
          takes longer to deliver its particles to the wall (at U = 14 m/s the solids move at
          about 3 m/s and the last piece forms after 0.33 s). 1.5 transits is shorter than
          duration at the study's U = 20 m/s (0.10-0.12 s per transit), so the study's bends
          keep their 0.2 s.
        units: "1"
        type: number
        exclusiveMinimum: 0
      max_duration:
        description: >-
          The longest a bend lasts, s, whatever its transits (also where the particles do not
          convey).
        units: "s"
        type: number
        exclusiveMinimum: 0
      record_interval:
        description: Simulated time between records of W'(t) and the near-wall diagnostics, s.
        units: "s"
        type: number
        exclusiveMinimum: 0
      snapshot_interval:
        description: >-
          Simulated time between snapshots of every particle in the flow (id, position,
          velocity, diameter, whether it has chipped or is a piece), s; rounded to whole
          records, t = 0 and the end always included (attrition export-vtk, attrition animate).
        units: "s"
        type: number
        exclusiveMinimum: 0
      chunk_interval:
        description: >-
          Simulated time between applications of the logged impacts (chipping shrinks, fragments
          are removed), s; rounded to a whole number of gas steps, at most record_interval.
        units: "s"
        type: number
        exclusiveMinimum: 0
      gas_time_step:
        description: >-
          Gas step of the bend, s (rounded to whole DEM steps): shorter than in development
          because the gas speeds up through the pile of particles at the wall (CFL limit).
        units: "s"
        type: number
        exclusiveMinimum: 0
      overlap_limit:
        description: >-
          Largest particle overlap, in radii, before the run stops. Head-on wall impacts at
          10 m/s overlap about 0.5 radii with the paper's soft springs (k_n = 1000 N/m), far more
          than the contacts of developed flow (dem.scene.overlap_limit).
        units: "1"
        type: number
        exclusiveMinimum: 0
        maximum: 1
      impacts:
        description: >-
          Which impacts attrite particles: walls_and_particles (the default: particle-wall and
          particle-particle impacts, each pair impact striking both particles at their relative
          normal approach speed, as the paper's text says: Ghadiri's model applied "based on
          inter-particle or particle-wall impact velocities"), walls (every particle-wall
          impact, the imposed wall and the pipe) or top_wall (the imposed wall only). Wall
          impacts alone give D 100-1500 times below the paper's; counting pair impacts too
          brings D within a factor of a few of it.
        enum: [walls, top_wall, walls_and_particles]
      comparison_impacts:
        description: >-
          The impacts counted by the comparison bends (files
          results/bend/bend_U{U}_e{e}_s{seed}{variant}.nc with variant _walls, _topwall or _pairs
          for walls, top_wall, walls_and_particles), which show what the choice of impacts does
          to D. Must differ from impacts.
        enum: [walls, top_wall, walls_and_particles]
      comparison_seeds:
        description: >-
          Which developed states are bent again with comparison_impacts: none, first_seed (of
          each restitution coefficient; the default) or all_seeds (doubles the bends).
        enum: [none, first_seed, all_seeds]
      fragments:
        description: >-
          What becomes of chips and fragments: fines (tallied and removed from the flow) or
          particles (pieces at least pieces.min_diameter across enter the flow as DEM particles;
          the DEM time step then follows the lightest piece).
        enum: [fines, particles]
      pieces:
        description: Pieces entering the flow as DEM particles (fragments = particles only).
        type: object
        additionalProperties: false
        required: [min_diameter, growth_time]
        properties:
          min_diameter:
            description: >-
              Smallest piece inserted as a DEM particle, m; smaller pieces stay fines (a sieve
              cut). It sets the smallest mass and so the DEM time step (t_c ~ sqrt(m)).
            units: "m"
            type: number
            exclusiveMinimum: 0
          growth_time:
            description: >-
              Time over which an inserted piece grows from the room it found to its size, s
              (radius expansion; its mass is final from the start).
            units: "s"
            type: number
            exclusiveMinimum: 0
      ghadiri:
        description: Ghadiri's model as simplified by the paper (Eqs. 19-20), SI units.
        type: object
        additionalProperties: false
        required: [chipping_speed, fragmentation_speed, coefficient]
        properties:
          chipping_speed:
            description: Normal impact speed at and above which a particle chips, m/s (paper 4).
            units: "m s-1"
            type: number
            exclusiveMinimum: 0
          fragmentation_speed:
            description: Normal impact speed at and above which it fragments, m/s (paper 13).
            units: "m s-1"
            type: number
            exclusiveMinimum: 0
          coefficient:
            description: >-
              The constant of Eqs. 19-20 (2e-4 in the paper, its "arbitrary but reasonable"
              choice), s^2/kg.
            units: "s2 kg-1"
            type: number
            exclusiveMinimum: 0
      near_wall_distance:
        description: >-
          Particles whose centre lies within this distance of the imposed wall make the near-wall
          granular temperature, m.
        units: "m"
        type: number
        exclusiveMinimum: 0
      histogram:
        description: Histogram of the normal impact speeds, per wall.
        type: object
        additionalProperties: false
        required: [speed_max, bins]
        properties:
          speed_max:
            description: >-
              Upper edge of the last regular bin, m/s (faster impacts in one more bin). 60 m/s:
              pair impacts strike at their relative approach speed, up to about twice the
              solids velocity, and the sweep's fastest gas (30 m/s) must stay inside the
              regular bins for the 90th percentiles of the impact speeds.
            units: "m s-1"
            type: number
            exclusiveMinimum: 0
          bins:
            description: >-
              Equal-width bins from 0 to speed_max (0.5 m/s wide by default, so that the
              chipping and fragmentation speeds fall on bin edges and the fractions of impacts
              above them are exact).
            units: "1"
            type: integer
            minimum: 1
      fit:
        description: >-
          Fits of W'(t) of every bend run (attrition.fitting, as for the literature series).
        type: object
        additionalProperties: false
        required: [models, confidence, profile_threshold, robust, rise_fraction,
                   short_time_fraction, sieve_size, snapshot_times]
        properties:
          models:
            description: >-
              Models fitted to each whole run (diffusion is Eq. 3, whose D is compared with the
              paper; free-plateau is Eq. 3's shape with a free extent, W' = 2 plateau
              W'_Eq3(D_free t)).
            type: array
            minItems: 1
            items: {enum: [diffusion, gwyn, first-order, free-plateau]}
            contains: {const: diffusion}
          rise_fraction:
            description: >-
              The headline D (D_rise) is Eq. 3 fitted up to the time a run's W' first reaches this
              fraction of its final value: a window the curve itself defines. Every bend curve
              rises within 0.02-0.15 s and is then flat far below Eq. 3's plateau of 1/2, so a fit
              over the whole run gives a D that depends on the run's length (e = 0.3, wall
              impacts: D falls 15-fold as the window grows from 0.02 to 0.5 s).
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          short_time_fraction:
            description: >-
              D_short_time is W' = 2 sqrt(D t / pi), Eq. 3's exact short-time limit, fitted up to
              the time W' first reaches this fraction of its final value (the initial t^1/2
              regime).
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          sieve_size:
            description: >-
              x_s = d / d_o of the sieve of the third reading of W' (the mass below it, as a
              shear-cell experiment weighs). 0.5: every chip of Eq. 19 in these runs is smaller
              (x = 0.18-0.45) and every chipped mother larger (x >= 0.87), so the sieve reading
              equals the fines reading; a sieve above 0.87 would start to count mothers.
            units: "1"
            type: number
            exclusiveMinimum: 0
            maximum: 1
          snapshot_times:
            description: >-
              Times since the wall (s) at which each run's simulated size distribution W(x, t)
              is compared with Eq. 2 (NaN past a run's end).
            units: "s"
            type: array
            minItems: 1
            items: {type: number, minimum: 0}
          confidence:
            description: Confidence level of the intervals.
            units: "1"
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
          profile_threshold:
            description: >-
              Relative half-width of the covariance interval above which the profile-likelihood
              interval is used instead.
            units: "1"
            type: number
            exclusiveMinimum: 0
          robust:
            description: >-
              none: least squares over every point (the default). outlier-test: least squares,
              then a Bonferroni test (level 0.01) of the largest externally studentized residual;
              a point it names is left out, the fit redone without it and the point named in
              the fit's warning (at most one point per fit). bisquare: Tukey's bisquare
              M-estimate (tuning constant 4.685, MAD scale) by iteratively reweighted least
              squares; points are weighed less the farther out they lie, and those of weight 0
              are left out and named (any number of points per fit).
            type: string
            enum: [none, outlier-test, bisquare]
      figures:
        description: Figures of the bend stage (Fig. 3 and the collapse beside the literature).
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG files.
            units: "inch-1"
            type: integer
            minimum: 10
  sweep:
    description: >-
      What sets D (the paper's closing conjecture: D as a function of granular temperature):
      `snakemake --cores 2 sweep` develops and bends every superficial gas velocity x
      restitution coefficient x seed below, with every other setting the study's (so the runs
      at gas.superficial_velocity, conveying.restitutions and conveying.seeds are the study's
      own files), and writes results/sweep/summary.nc, results/sweep/laws.nc and the sweep's
      figures.
    type: object
    additionalProperties: false
    required: [velocities, restitutions, seeds, figures]
    properties:
      velocities:
        description: >-
          Superficial gas velocities U, m/s. The paper gives none; the study's is
          gas.superficial_velocity (20 m/s). At 14 m/s the developed solids still rise, at
          about 3 m/s (slip about 7 m/s); a point whose solids do not rise is kept and marked
          (conveys = 0 in the summary). Above the study's U the gas steps shorten in
          proportion (the coupling interval and bend.gas_time_step), keeping its Courant
          number.
        units: "m s-1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      restitutions:
        description: >-
          Coefficients of restitution (both contacts): the paper's three and two more elastic.
        units: "1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      seeds:
        description: Seeds of the insertion, an ensemble per grid point (the spread of D).
        units: "1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      figures:
        description: Figures of the sweep.
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG files.
            units: "inch-1"
            type: integer
            minimum: 10
  stability:
    description: >-
      The stability atlas (`snakemake --cores 2 stability`): where each solver actually fails
      against where its guard refuses or stops, one results/stability/<solver>.nc and one figure
      each. The guards are switched off for the atlas by an option of the functions only, never
      by this configuration.
    type: object
    additionalProperties: false
    required: [scale, figures]
    properties:
      scale:
        description: >-
          full (the atlas of the README, under 10 minutes on two cores) or reduced (coarse
          sweeps of the same ranges, seconds each: what CI and the tests run).
        enum: [full, reduced]
      figures:
        description: Figures of the stability atlas.
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG files.
            units: "inch-1"
            type: integer
            minimum: 50
  realism:
    description: >-
      Does D survive a physical contact? `snakemake --cores 2 realism` bends the study's
      developed states (at velocity, restitutions and seeds below) with stiffer linear springs
      and with the Hertz-Mindlin law of dem.contact.hertz, develops and bends them at
      developed_stiffnesses as well (whether bending a soft-spring state with stiff contacts is
      a valid shortcut), and writes results/realism/contact.nc and its figure.
      `snakemake --cores 2 sweep_stiff` runs the sweep section below (development and bend at
      its stiffness) by the sweep's own summary and laws, under results/realism/sweep/.
      Neither is part of the study's default target.
    type: object
    additionalProperties: false
    required: [velocity, restitutions, seeds, stiffnesses, hertz, developed_stiffnesses, sweep, figures]
    properties:
      velocity:
        description: Superficial gas velocity (m/s) of the bends; the study's is 20 m/s.
        units: "m s-1"
        type: number
        exclusiveMinimum: 0
      restitutions:
        description: Coefficients of restitution (both contacts); the paper's three.
        units: "1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      seeds:
        description: Seeds of the developed states bent (the study's seeds).
        units: "1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      stiffnesses:
        description: >-
          The ladder of linear normal stiffnesses k_n (N/m); k_t/k_n stays dem.scene's (the
          paper's 2/7). The entry equal to dem.scene.stiffness_normal is the study's own bend.
          Contacts of the soft developed state are carried over to the stiffer springs with
          each contact's elastic energy kept (attrition.bend.carry_over).
        units: "N m-1"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      hertz:
        description: Also bend with the Hertz-Mindlin law of dem.contact.hertz.
        type: boolean
      developed_stiffnesses:
        description: >-
          Stiffnesses of the ladder at which the whole run is made (development and bend), to
          judge the shortcut of bending the soft-spring developed state.
        units: "N m-1"
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      sweep:
        description: >-
          The sweep past 20 m/s at a stiffness that carries it (the paper's springs overlap
          more than 0.9 radii at 25-30 m/s): every velocity x restitution x seed developed and
          bent at that stiffness.
        type: object
        additionalProperties: false
        required: [stiffness, velocities, restitutions, seeds]
        properties:
          stiffness:
            description: Linear normal stiffness k_n (N/m) of the sweep's runs.
            units: "N m-1"
            type: number
            exclusiveMinimum: 0
          velocities:
            description: Superficial gas velocities (m/s).
            units: "m s-1"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
          restitutions:
            description: Coefficients of restitution (both contacts).
            units: "1"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
          seeds:
            description: Seeds of the insertion.
            units: "1"
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 0}
      figures:
        description: Figures of the realism stage.
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG files.
            units: "inch-1"
            type: integer
            minimum: 10
