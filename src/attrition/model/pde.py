"""A finite-difference solver of Eq. 1, independent of the series of Eqs. 2-3 it verifies.

Solves, on a uniform grid of ``n_points`` nodes over ``0 <= x <= 1`` (both boundaries included),

    dW/dt = D d2W/dx2                                        (Eq. 1)
    W(0, t) = 0,   W(1, t) = 1,   W(x, 0) = 0 for x < 1      (the paper's conditions)

or, with ``initial``, from any initial profile W(x, 0) given at the nodes (a measured feed:
:mod:`attrition.model.initial_profile` solves that case exactly and is verified against this).

with one of two schemes:

``crank_nicolson``
    second order in space and time and unconditionally stable. The start is discontinuous
    (W jumps from 0 to 1 at x = 1), which excites grid-scale modes that Crank-Nicolson damps only
    weakly when D dt / dx^2 is large; as Rannacher (1984) showed, a few backward-Euler half steps
    at the start damp them and restore second order. ``rannacher_steps = 0`` gives plain
    Crank-Nicolson, kept to show what goes wrong without them.
``ftcs``
    forward Euler in time, central in space: first order in time, second in space, stable only
    for D dt / dx^2 <= 1/2 (refused above it).

Crank-Nicolson is stable at any step but not accurate at every step; two guards refuse what the
stability atlas (:mod:`attrition.stability.pde`) measured to be more than 1 % wrong
(:func:`crank_nicolson_refusal`): fewer than ``CN_MIN_FULL_STEPS`` full steps after the
Rannacher start (one or two full steps: 1-2 % wrong in W' and W), and a grid-scale mode of the
discontinuous start left above ``CN_MAX_GRID_MODE`` of its size at ``t_end`` (plain
Crank-Nicolson at large D dt/dx^2: 2-90 % wrong in W).

The attrited fraction W'(t) is the trapezoidal integral of the grid solution over x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import cho_solve_banded, cholesky_banded

from attrition.io.checks import positive

__all__ = [
    "CN_MAX_GRID_MODE",
    "CN_MIN_FULL_STEPS",
    "FTCS_STABILITY_LIMIT",
    "PdeSolution",
    "Scheme",
    "crank_nicolson_refusal",
    "grid_mode_left",
    "solve",
]

Scheme = Literal["crank_nicolson", "ftcs"]
FTCS_STABILITY_LIMIT: Final = 0.5
"""Largest diffusion number D dt / dx^2 for which FTCS is stable."""
CN_MIN_FULL_STEPS: Final = 4
"""Fewest full Crank-Nicolson steps to t_end: with one or two its W' is 1-2 % wrong at
D t = 0.1 (the stability atlas), with three 0.7 %, with four 0.5 %."""
CN_MAX_GRID_MODE: Final = 0.05
"""Largest share of the discontinuous start's grid-scale mode that may be left at t_end: the
nodal error of W is about a tenth of it (plain Crank-Nicolson, the stability atlas)."""


def grid_mode_left(diffusion_number: float, n_points: int, rannacher_steps: int,
                   full_steps: int) -> float:  # fmt: skip
    """The factor by which the grid's highest mode (M = n_points - 2 interior nodes, eigenvalue
    4 s of tridiag(-1, 2, -1), s = sin^2(pi M / (2 (M + 1)))) is multiplied from the start to
    t_end: 1 / (1 + 2 lambda s) per backward-Euler half step, |1 - 2 lambda s| / (1 + 2 lambda s)
    per Crank-Nicolson step (lambda = D dt / dx^2)."""
    interior = n_points - 2
    a = 2.0 * diffusion_number * math.sin(math.pi * interior / (2 * (interior + 1))) ** 2
    return (1.0 + a) ** -rannacher_steps * (abs(1.0 - a) / (1.0 + a)) ** full_steps


def crank_nicolson_refusal(diffusion_number: float, n_points: int, rannacher_steps: int,
                           full_steps: int) -> str | None:  # fmt: skip
    """Why Crank-Nicolson refuses these steps (see the module docstring), or None."""
    if full_steps < CN_MIN_FULL_STEPS:
        return (
            f"Crank-Nicolson is inaccurate here: {full_steps} full step(s) after the "
            f"{rannacher_steps} Rannacher half steps reach t_end, fewer than "
            f"{CN_MIN_FULL_STEPS}; use a smaller dt"
        )
    left = grid_mode_left(diffusion_number, n_points, rannacher_steps, full_steps)
    if left > CN_MAX_GRID_MODE:
        return (
            f"Crank-Nicolson is inaccurate here: the start's grid-scale oscillation is damped "
            f"only to {left:.3g} of its size by t_end (at most {CN_MAX_GRID_MODE}) with "
            f"D dt / dx^2 = {diffusion_number:.6g} and {rannacher_steps} Rannacher half steps; "
            "use Rannacher half steps or a smaller dt"
        )
    return None


@dataclass(frozen=True)
class PdeSolution:
    """Grid solution of Eq. 1 at ``t_end``.

    Attributes
    ----------
    x : (n_points,) dimensionless size d / d_o of the nodes, 0 to 1.
    weight_fraction : (n_points,) W(x, t_end), dimensionless.
    attrited_fraction : W'(t_end), trapezoidal integral of ``weight_fraction``, dimensionless.
    t_end : time reached (unit of 1 / D).   dt : time step used (same unit).
    n_steps : number of steps taken (Rannacher half steps count as one each).
    diffusion_number : D dt / dx^2 of the full steps.
    """

    x: NDArray[np.float64]
    weight_fraction: NDArray[np.float64]
    attrited_fraction: float
    t_end: float
    dt: float
    n_steps: int
    diffusion_number: float


def _implicit_factor(n_interior: int, theta_lambda: float) -> NDArray[np.float64]:
    """Cholesky factor (banded, upper form) of I + theta_lambda * tridiag(-1, 2, -1)."""
    bands = np.empty((2, n_interior))
    bands[0, 0] = 0.0
    bands[0, 1:] = -theta_lambda
    bands[1, :] = 1.0 + 2.0 * theta_lambda
    return cholesky_banded(bands, lower=False)


def _laplacian(interior: NDArray[np.float64], upper_boundary: float) -> NDArray[np.float64]:
    """tridiag(1, -2, 1) on the interior values; W = 0 below them and ``upper_boundary`` above."""
    padded = np.concatenate(([0.0], interior, [upper_boundary]))
    return padded[:-2] - 2.0 * padded[1:-1] + padded[2:]


def solve(
    *,
    scheme: Scheme,
    n_points: int,
    dt: float,
    t_end: float,
    D: float = 1.0,
    rannacher_steps: int = 4,
    initial: NDArray[np.float64] | None = None,
    unguarded: bool = False,
) -> PdeSolution:
    """Integrate Eq. 1 from t = 0 to ``t_end`` with time step close to ``dt``.

    The step is shrunk so that a whole number of steps reaches ``t_end`` exactly.

    Parameters
    ----------
    scheme : ``"crank_nicolson"`` or ``"ftcs"``.
    n_points : grid nodes including both boundaries (>= 3).
    dt, t_end : time step and end time (unit of 1 / D).
    D : attrition diffusivity (1 / unit of time).
    rannacher_steps : backward-Euler half steps that start Crank-Nicolson (ignored by FTCS).
    initial : (n_points,) W(x, 0) at the nodes, dimensionless (default: 0 below x = 1, the
        paper's single-size feed); its end values are replaced by the boundary values 0 and 1.
    unguarded : run FTCS above its stability limit, and Crank-Nicolson where
        :func:`crank_nicolson_refusal` refuses, instead of refusing (for the stability atlas,
        :mod:`attrition.stability.pde`, that measures where they fail, and the verification's
        plain Crank-Nicolson, kept to show that failure; never from the configuration).
    """
    if scheme not in ("crank_nicolson", "ftcs"):
        raise ValueError(f"scheme must be 'crank_nicolson' or 'ftcs', got {scheme!r}")
    if not isinstance(n_points, int) or n_points < 3:
        raise ValueError(f"n_points must be an integer >= 3, got {n_points!r}")
    if not isinstance(rannacher_steps, int) or rannacher_steps < 0:
        raise ValueError(f"rannacher_steps must be an integer >= 0, got {rannacher_steps!r}")
    dt = positive("dt", dt)
    t_end = positive("t_end", t_end)
    D = positive("D", D)

    dx = 1.0 / (n_points - 1)
    startup = rannacher_steps if scheme == "crank_nicolson" else 0
    startup_time = startup * dt / 2
    if startup_time >= t_end:
        raise ValueError(
            f"t_end = {t_end!r} is within the {startup} Rannacher half steps of dt = {dt!r}"
        )
    n_full = max(1, math.ceil((t_end - startup_time) / dt - 1e-9))
    step = t_end / (n_full + startup / 2)
    diffusion_number = D * step / dx**2
    if initial is None:
        interior = np.zeros(n_points - 2)
    else:
        start = np.asarray(initial, dtype=float)
        if start.shape != (n_points,) or not np.isfinite(start).all():
            raise ValueError(
                f"initial must hold {n_points} finite values (one per node), got shape "
                f"{start.shape}"
            )
        interior = start[1:-1].copy()

    if scheme == "ftcs":
        if diffusion_number > FTCS_STABILITY_LIMIT and not unguarded:
            raise ValueError(
                f"FTCS is unstable here: D dt / dx^2 = {diffusion_number:.6g} exceeds its "
                f"stability limit {FTCS_STABILITY_LIMIT} "
                f"(dt = {step:.6g}, dx = {dx:.6g}, D = {D:.6g}); "
                f"use dt <= {FTCS_STABILITY_LIMIT * dx**2 / D:.6g} or Crank-Nicolson"
            )
        for _ in range(n_full):
            interior = interior + diffusion_number * _laplacian(interior, 1.0)
    else:
        refusal = crank_nicolson_refusal(diffusion_number, n_points, startup, n_full)
        if refusal is not None and not unguarded:
            raise ValueError(f"{refusal} (dt = {step:.6g}, dx = {dx:.6g}, D = {D:.6g})")
        # A backward-Euler half step and a Crank-Nicolson step share the matrix I + (lambda/2) A.
        half = diffusion_number / 2
        factor = (_implicit_factor(interior.size, half), False)
        for _ in range(startup):
            rhs = interior.copy()
            rhs[-1] += half
            interior = cho_solve_banded(factor, rhs)
        for _ in range(n_full):
            rhs = interior + half * _laplacian(interior, 1.0)
            rhs[-1] += half
            interior = cho_solve_banded(factor, rhs)

    profile = np.concatenate(([0.0], interior, [1.0]))
    x = np.linspace(0.0, 1.0, n_points)
    return PdeSolution(
        x=x,
        weight_fraction=profile,
        attrited_fraction=float(np.trapezoid(profile, x)),
        t_end=t_end,
        dt=step,
        n_steps=n_full + startup,
        diffusion_number=diffusion_number,
    )
