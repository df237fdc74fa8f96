$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of the attrition study pipeline (a reproduction of Lim & Wang 2005). Every key
  is validated before any rule runs.
type: object
additionalProperties: false
required: [model, literature]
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
            type: number
            exclusiveMinimum: 0
          tau_max:
            description: Largest dimensionless time D*t of the error range.
            type: number
            exclusiveMinimum: 0
          n_error_points:
            description: >-
              Log-spaced D*t values at which each method is compared with the 40-digit mpmath
              reference.
            type: integer
            minimum: 2
          timing_array_size:
            description: Elements of the log-spaced D*t array on which each method is timed.
            type: integer
            minimum: 1
          naive_terms:
            description: Numbers of terms (n = 1..N of Eq. 3) of the truncated sums benchmarked.
            type: array
            minItems: 1
            items: {type: integer, minimum: 1}
          repeats:
            description: Timings per method; the fastest is reported (the least disturbed run).
            type: integer
            minimum: 1
          max_timing_seconds:
            description: >-
              Budget per timing of a truncated sum; a sum too slow for the full array is timed
              on a leading slice of it and reported per element (the slice size is recorded).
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
            type: number
            exclusiveMinimum: 0
          space_points:
            description: Grid sizes (nodes including both boundaries) of the refinement study.
            type: array
            minItems: 3
            items: {type: integer, minimum: 3}
          courant_cn:
            description: >-
              Crank-Nicolson time step as a multiple of the grid spacing, D*dt = c*dx, so that
              time and space errors shrink together at second order.
            type: number
            exclusiveMinimum: 0
          lambda_ftcs:
            description: >-
              FTCS diffusion number D*dt/dx^2 (must not exceed its stability limit 1/2); fixed
              while refining, so its first-order time error falls as dx^2.
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
          rannacher_steps:
            description: >-
              Backward-Euler half steps that start Crank-Nicolson (Rannacher 1984), damping the
              oscillations that the discontinuous start W(x, 0) = 0, W(1, 0) = 1 excites.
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
            type: number
            exclusiveMinimum: 0
          tau_max:
            description: Largest D*t drawn.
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
        type: integer
        minimum: 3
      fit:
        description: The least-squares fits (attrition.fitting).
        type: object
        additionalProperties: false
        required: [models, confidence, profile_threshold]
        properties:
          models:
            description: Models fitted to every series.
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [diffusion, gwyn, first-order]}
          confidence:
            description: Confidence level of the parameter intervals.
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
          profile_threshold:
            description: >-
              Relative half-width of the covariance interval above which the curvature counts
              as poor and lmfit's profile-likelihood conf_interval gives the interval instead.
            type: number
            exclusiveMinimum: 0
      figures:
        description: Figures 1, 2 and the Gwyn comparison.
        type: object
        additionalProperties: false
        required: [dpi]
        properties:
          dpi:
            description: Resolution of the PNG figures.
            type: integer
            minimum: 50
