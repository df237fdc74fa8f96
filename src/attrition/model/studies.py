"""The model stage's studies, each a function returning a self-describing ``xarray.Dataset``.

* :func:`series_benchmark`: run time against maximum relative error, for the paper's truncated
  Eq. 3 sum and the exact evaluator (a benchmark: its timings are measurements, not checks).
* :func:`pde_verification`: the finite-difference solution of Eq. 1 (:mod:`attrition.pde`)
  against the exact Eqs. 2-3 as the grid and the step shrink, with the measured order.
* :func:`model_limits`: W'(D t) beside its short-time limit 2 sqrt(D t / pi) and plateau 1/2.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from functools import partial

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from attrition import model
from attrition.io.netcdf import text_variable, variable
from attrition.io.settings import (
    ModelLimitsSettings,
    PdeVerificationSettings,
    SeriesBenchmarkSettings,
)
from attrition.model import pde
from attrition.model.reference import reference_attrited_fraction

__all__ = ["model_limits", "observed_order", "pde_verification", "series_benchmark"]

EXACT = "exact"


def _evaluator(n_terms: int) -> Callable[[NDArray[np.float64]], object]:
    """W'(tau) by the exact evaluator (n_terms = 0) or the sum truncated after n = n_terms."""
    if n_terms == 0:
        return partial(model.attrited_fraction, D=1.0)
    return partial(model.naive_series, D=1.0, n_terms=n_terms)


def _best_time(function: Callable[[], object], repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def series_benchmark(settings: SeriesBenchmarkSettings) -> xr.Dataset:
    """Run time and maximum relative error of each way of evaluating Eq. 3 over [tau_min, tau_max].

    Errors are measured against a 40-digit mpmath reference at ``n_error_points`` log-spaced
    D t. Each method is timed on a log-spaced array of ``timing_array_size`` elements (the best of
    ``repeats``); a truncated sum whose estimated time exceeds ``max_timing_seconds`` is timed on
    a leading slice of that array instead, and every time is also reported per element (all
    fields of ``settings``, config ``model.series_benchmark``).
    """
    tau_min, tau_max = settings.tau_min, settings.tau_max
    n_error_points, timing_array_size = settings.n_error_points, settings.timing_array_size
    naive_terms, repeats = settings.naive_terms, settings.repeats
    max_timing_seconds = settings.max_timing_seconds
    if not 0 < tau_min < tau_max:
        raise ValueError(f"need 0 < tau_min < tau_max, got {tau_min!r}, {tau_max!r}")
    tau_errors = np.logspace(math.log10(tau_min), math.log10(tau_max), n_error_points)
    reference = reference_attrited_fraction(tau_errors)
    tau_timing = np.logspace(math.log10(tau_min), math.log10(tau_max), timing_array_size)

    methods = [EXACT, *(f"naive_{n}" for n in naive_terms)]
    terms = [0, *naive_terms]
    relative_error = np.empty((len(methods), n_error_points))
    seconds = np.empty(len(methods))
    elements = np.empty(len(methods), dtype=np.int64)

    model.attrited_fraction(tau_timing[:8], 1.0)  # compile (or load) the kernels first
    # cost of one term on one element, from a short sum, to size the slices of the long ones
    probe = tau_timing[: min(timing_array_size, 100_000)]
    per_term_element = _best_time(partial(_evaluator(20), probe), 2) / (10 * probe.size)

    for i, n_terms in enumerate(terms):
        evaluate = _evaluator(n_terms)
        size = timing_array_size
        if n_terms > 0:
            estimate = per_term_element * math.ceil(n_terms / 2) * timing_array_size
            if estimate > max_timing_seconds:
                size = max(1000, int(timing_array_size * max_timing_seconds / estimate))
                size = min(size, timing_array_size)
        # the slice keeps the log spacing over the whole range: timing must not favour any D t
        chunk = tau_timing[:: max(1, timing_array_size // size)][:size]
        elements[i] = chunk.size
        seconds[i] = _best_time(partial(evaluate, chunk), repeats)
        values = np.asarray(evaluate(tau_errors))
        relative_error[i] = np.abs(values - reference) / reference

    per_element = seconds / elements
    ds = xr.Dataset(
        {
            "relative_error": variable(
                ("evaluator", "tau"),
                relative_error,
                "1",
                "relative error of W' against the mpmath reference",
            ),
            "max_relative_error": variable(
                "evaluator",
                relative_error.max(axis=1),
                "1",
                "maximum relative error over the D t range",
            ),
            "seconds_per_element": variable(
                "evaluator", per_element, "s", "run time per evaluated element (best of repeats)"
            ),
            "seconds_per_array": variable(
                "evaluator",
                per_element * timing_array_size,
                "s",
                f"run time for the {timing_array_size}-element array "
                "(measured, or scaled from the timed slice)",
            ),
            "timed_elements": variable("evaluator", elements, "1", "elements in the timed array"),
            "reference": variable("tau", reference, "1", "W' from the 40-digit mpmath reference"),
        },
        coords={
            # labels, not numbers: a long_name and no units
            "evaluator": text_variable("evaluator", methods, "evaluation of Eq. 3"),
            "n_terms": variable(
                "evaluator", np.array(terms), "1", "terms n = 1..N of the truncated sum (0: exact)"
            ),
            "tau": variable("tau", tau_errors, "1", "dimensionless time D t"),
        },
        attrs={
            "timing_array_size": timing_array_size,
            "timing_repeats": repeats,
            "comment": "Timings are single-threaded wall-clock measurements on the build "
            "machine; errors are exact. 'naive_N' is Eq. 3 as printed, truncated after n = N.",
        },
    )
    return ds


def observed_order(step: NDArray[np.float64], error: NDArray[np.float64]) -> NDArray[np.float64]:
    """Order p between successive refinements: log(e_i / e_{i+1}) / log(h_i / h_{i+1})."""
    return np.log(error[:-1] / error[1:]) / np.log(step[:-1] / step[1:])


def pde_verification(settings: PdeVerificationSettings) -> xr.Dataset:
    """Errors of the Eq. 1 solver against Eqs. 2-3 at D t = tau_end as dx and dt shrink together.

    Three schemes: Crank-Nicolson with D dt = c dx (c = ``courant_cn``) and ``rannacher_steps``
    backward-Euler half steps at the start; the same without them (to show the loss of
    convergence that the discontinuous start causes); FTCS at a fixed D dt / dx^2 =
    ``lambda_ftcs``, on grids of ``space_points`` nodes (config ``model.pde_verification``).
    """
    tau_end, courant_cn, lambda_ftcs = settings.tau_end, settings.courant_cn, settings.lambda_ftcs
    rannacher_steps = settings.rannacher_steps
    schemes = {
        "crank_nicolson": ("crank_nicolson", rannacher_steps),
        "crank_nicolson_plain": ("crank_nicolson", 0),
        "ftcs": ("ftcs", 0),
    }
    points = np.asarray(settings.space_points, dtype=np.int64)
    dx = 1.0 / (points - 1)
    shape = (len(schemes), points.size)
    max_error, fraction_error, dt_used, seconds = (np.empty(shape) for _ in range(4))
    exact_fraction = model.attrited_fraction(tau_end, 1.0)
    for i, (scheme, startup) in enumerate(schemes.values()):
        for j, n_points in enumerate(points):
            dt = courant_cn * dx[j] if scheme == "crank_nicolson" else lambda_ftcs * dx[j] ** 2
            run = partial(
                pde.solve,
                scheme=scheme,
                n_points=int(n_points),
                dt=dt,
                t_end=tau_end,
                rannacher_steps=startup,
                # plain Crank-Nicolson is refused where it fails: kept here to show that failure
                unguarded=scheme == "crank_nicolson" and startup == 0,
            )
            solution = run()
            seconds[i, j] = _best_time(run, repeats=3)
            exact = model.weight_fraction(solution.x, tau_end, 1.0)
            max_error[i, j] = np.abs(solution.weight_fraction - exact).max()
            fraction_error[i, j] = abs(solution.attrited_fraction - exact_fraction)
            dt_used[i, j] = solution.dt

    order_w = np.array([observed_order(dx, e) for e in max_error])
    order_f = np.array([observed_order(dx, e) for e in fraction_error])
    return xr.Dataset(
        {
            "max_error": variable(
                ("scheme", "grid"),
                max_error,
                "1",
                "maximum nodal error of W(x, t_end) against Eq. 2",
            ),
            "attrited_fraction_error": variable(
                ("scheme", "grid"), fraction_error, "1", "absolute error of W'(t_end) against Eq. 3"
            ),
            "dt": variable(("scheme", "grid"), dt_used, "1", "time step D dt (dimensionless)"),
            "run_time": variable(
                ("scheme", "grid"), seconds, "s", "wall-clock time of the solve (best of 3)"
            ),
            "order_max_error": variable(
                ("scheme", "refinement"), order_w, "1", "observed order of max_error between grids"
            ),
            "order_attrited_fraction": variable(
                ("scheme", "refinement"), order_f, "1", "observed order of attrited_fraction_error"
            ),
        },
        coords={
            # labels, not numbers: a long_name and no units
            "scheme": text_variable("scheme", list(schemes), "time-stepping scheme"),
            "grid": variable("grid", np.arange(points.size), "1", "grid index"),
            "n_points": variable("grid", points, "1", "grid nodes"),
            "dx": variable("grid", dx, "1", "grid spacing in x = d / d_o"),
            "refinement": variable(
                "refinement",
                np.arange(points.size - 1),
                "1",
                "refinement from grid i to grid i + 1",
            ),
        },
        attrs={"tau_end": tau_end, "courant_cn": courant_cn, "lambda_ftcs": lambda_ftcs},
    )


def model_limits(settings: ModelLimitsSettings, *, n_points: int = 400) -> xr.Dataset:
    """W'(D t) with its two limits, and the paper's truncated sum for contrast, at ``n_points``
    log-spaced D t from ``tau_min`` to ``tau_max`` (config ``model.model_limits``)."""
    tau = np.logspace(math.log10(settings.tau_min), math.log10(settings.tau_max), n_points)
    return xr.Dataset(
        {
            "attrited_fraction": variable(
                "tau", model.attrited_fraction_of_tau(tau), "1", "W'(D t), Eq. 3 evaluated exactly"
            ),
            "short_time_limit": variable(
                "tau",
                model.short_time_limit(tau, 1.0),
                "1",
                "short-time limit 2 sqrt(D t / pi) (Gwyn law, m = 1/2)",
            ),
            "naive_series_100": variable(
                "tau",
                model.naive_series(tau, 1.0, 100),
                "1",
                "Eq. 3 as printed, truncated after n = 100",
            ),
            "plateau": variable((), model.PLATEAU, "1", "limit of W' as D t -> inf"),
        },
        coords={"tau": variable("tau", tau, "1", "dimensionless time D t")},
    )
