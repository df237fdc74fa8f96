"""Fluid drag on a particle: the Di Felice (1994) model, Eqs. 10-14 of Lim & Wang (2005).

The law is written once, as scalar Numba functions that the coupled step calls
(:func:`attrition.gas.coupling_kernels.di_felice_drag_loop`) and that compiled ufuncs apply
over arrays for the checked array functions below; SI units throughout:

- Eq. 14, :func:`reynolds_scalar` / :func:`particle_reynolds`: ``Re_p = 2 rho_f R |u - v| / mu_f``.
  The paper prints ``u_c`` in the denominator; the symbol list under the equations names the
  fluid viscosity ``mu_f`` and no ``u_c``, and only a viscosity makes ``Re_p`` dimensionless, so
  ``u_c`` is a misprint for ``mu_f``.
- Eq. 13, :func:`drag_coefficient_scalar` / :func:`drag_coefficient`:
  ``c_d0 = (0.63 + 4.8 / Re_p**0.5)**2`` (Dallavalle's single-sphere correlation, as used by
  Di Felice 1994).
- Eq. 12, :func:`voidage_exponent_scalar` / :func:`voidage_exponent`:
  ``chi = 3.7 - 0.65 exp(-(1.5 - log10 Re_p)**2 / 2)``.
- Eq. 11, :func:`single_particle_drag`: ``f_f0 = 0.5 c_d0 rho_f pi R**2 |u - v| (u - v)``.
- Eq. 10, :func:`di_felice_drag`: ``f_f = f_f0 eps**(-chi)``; per unit slip,
  :func:`di_felice_beta` / :func:`drag_per_slip`.

Zero slip. Eq. 13 diverges as ``Re_p -> 0`` but Eq. 11 does not: since
``|w| (0.63 + 4.8 / Re_p**0.5)**2 = (0.63 |w|**0.5 + 4.8 (mu_f / (2 rho_f R))**0.5)**2`` for the
slip ``w = u - v``, the drag is evaluated in that form (:func:`di_felice_beta`), which holds no
division by the slip. Its limit is linear in the slip, ``f_f0 -> (4.8**2 / 4) pi mu_f R w =
5.76 pi mu_f R w``, 0.96 times Stokes' ``6 pi mu_f R w``: Dallavalle's fit is not exact in the
Stokes regime, and the code keeps the fit rather than patching it. ``chi -> 3.7`` in the same
limit (the exponential underflows to 0).

The scalar functions do not check their arguments (they run inside the compiled step); the
array functions check theirs and raise ValueError naming the argument and the value.

:func:`terminal_velocity` solves weight (less buoyancy, if asked) = drag of Eqs. 10-14 for the
settling speed with Brent's method.

Sources: Di Felice, R. (1994) Int. J. Multiphase Flow 20, 153-159, Eqs. 5, 9, 14 there;
Dallavalle, J. M. (1948) Micromeritics, Pitman, for Eq. 13.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

from attrition.io.checks import positive, positive_array

__all__ = [
    "STOKES_LIMIT_FACTOR",
    "di_felice_beta",
    "di_felice_drag",
    "drag_coefficient",
    "drag_coefficient_scalar",
    "drag_per_slip",
    "particle_reynolds",
    "reynolds_scalar",
    "single_particle_drag",
    "terminal_velocity",
    "voidage_exponent",
    "voidage_exponent_scalar",
]

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

STOKES_LIMIT_FACTOR = 4.8**2 / 24.0
"""Ratio of Eq. 11 at vanishing Re_p to Stokes' drag 6 pi mu R w: 4.8**2 / 24 = 0.96."""

_RE_FLOOR = 1.0e-300  # Re_p below this is treated as this in log10 (Eq. 12), to stay finite

# --- the law, once: scalar functions (the coupled step calls these) ---------------------------


@numba.njit(cache=True, fastmath=False)
def reynolds_scalar(
    slip_speed: float, radius: float, fluid_density: float, viscosity: float
) -> float:
    """Eq. 14, ``Re_p = 2 rho_f R |w| / mu_f`` (1): slip speed in m/s, R in m, rho_f in
    kg/m^3, mu_f in Pa s (the paper's ``u_c``, a misprint)."""
    return 2.0 * fluid_density * radius * slip_speed / viscosity  # Eq. 14


@numba.njit(cache=True, fastmath=False)
def drag_coefficient_scalar(reynolds: float) -> float:
    """Eq. 13, ``c_d0 = (0.63 + 4.8 / Re_p**0.5)**2`` (1), for ``Re_p > 0``."""
    return (0.63 + 4.8 / math.sqrt(reynolds)) ** 2  # Eq. 13


@numba.njit(cache=True, fastmath=False)
def voidage_exponent_scalar(reynolds: float) -> float:
    """Eq. 12, ``chi = 3.7 - 0.65 exp(-(1.5 - log10 Re_p)**2 / 2)`` (1); ``Re_p >= 0``
    (3.7 at 0)."""
    re = max(reynolds, _RE_FLOOR)
    t = 1.5 - math.log10(re)
    return 3.7 - 0.65 * math.exp(-0.5 * t * t)  # Eq. 12


@numba.njit(cache=True, fastmath=False)
def di_felice_beta(
    slip_speed: float, radius: float, porosity: float, fluid_density: float, viscosity: float
) -> float:
    """Drag per unit slip (kg/s), ``f_f = beta (u - v)``: Eqs. 10, 11, 13 with Eq. 14,

    ``beta = 0.5 rho_f pi R**2 (0.63 |w|**0.5 + 4.8 (mu_f / (2 rho_f R))**0.5)**2 eps**(-chi)``,
    finite at zero slip (module notes). ``porosity`` eps in (0, 1].
    """
    root = 0.63 * math.sqrt(slip_speed) + 4.8 * math.sqrt(
        viscosity / (2.0 * fluid_density * radius)
    )  # sqrt(c_d0 |w|), Eqs. 13-14
    beta0 = 0.5 * fluid_density * math.pi * radius * radius * root * root  # Eq. 11 / |w|
    re = reynolds_scalar(slip_speed, radius, fluid_density, viscosity)  # Eq. 14
    return beta0 * porosity ** (-voidage_exponent_scalar(re))  # Eq. 10


# --- the same functions over arrays (broadcasting, compiled) ----------------------------------

# Compiled on first use (a DUFunc), for the float64 arrays the checks below hand them.


@numba.vectorize(cache=True)
def _reynolds_ufunc(slip_speed, radius, fluid_density, viscosity):
    return reynolds_scalar(slip_speed, radius, fluid_density, viscosity)


@numba.vectorize(cache=True)
def _drag_coefficient_ufunc(reynolds):
    return drag_coefficient_scalar(reynolds)


@numba.vectorize(cache=True)
def _voidage_exponent_ufunc(reynolds):
    return voidage_exponent_scalar(reynolds)


@numba.vectorize(cache=True)
def _beta_ufunc(slip_speed, radius, porosity, fluid_density, viscosity):
    return di_felice_beta(slip_speed, radius, porosity, fluid_density, viscosity)


# --- checked array functions ------------------------------------------------------------------


def _porosity(value: ArrayLike) -> FloatArray:
    array = positive_array("porosity", value)
    if np.any(array > 1.0):
        raise ValueError(f"porosity must lie in (0, 1], got {array[array > 1.0].flat[0]!r}")
    return array


def _slip(value: ArrayLike) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim < 1 or array.shape[-1] != 3:
        raise ValueError(f"slip must have shape [..., 3], got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError("slip must be finite")
    return array


def particle_reynolds(
    slip_speed: ArrayLike, radius: ArrayLike, fluid_density: float, viscosity: float
) -> FloatArray:
    """Particle Reynolds number, Eq. 14: ``Re_p = 2 rho_f R |u - v| / mu_f`` (dimensionless).

    ``slip_speed`` |u - v| in m/s (>= 0), ``radius`` R in m, ``fluid_density`` rho_f in kg/m^3,
    ``viscosity`` mu_f in Pa s (the paper's ``u_c`` is a misprint for mu_f; see module notes).
    """
    w = positive_array("slip_speed", slip_speed, allow_zero=True)
    r = positive_array("radius", radius)
    rho = positive("fluid_density", fluid_density)
    mu = positive("viscosity", viscosity)
    return _reynolds_ufunc(w, r, rho, mu)


def drag_coefficient(reynolds: ArrayLike) -> FloatArray:
    """Single-particle drag coefficient, Eq. 13: ``c_d0 = (0.63 + 4.8 / Re_p**0.5)**2``.

    Defined for ``Re_p > 0`` only (it diverges at 0; :func:`single_particle_drag` does not).
    """
    return _drag_coefficient_ufunc(positive_array("reynolds", reynolds))


def voidage_exponent(reynolds: ArrayLike) -> FloatArray:
    """Di Felice's exponent, Eq. 12: ``chi = 3.7 - 0.65 exp(-(1.5 - log10 Re_p)**2 / 2)``.

    ``Re_p >= 0``; at ``Re_p = 0`` it takes its limit 3.7. Between 3.05 (Re_p = 10**1.5) and 3.7.
    """
    return _voidage_exponent_ufunc(positive_array("reynolds", reynolds, allow_zero=True))


def drag_per_slip(
    slip_speed: ArrayLike,
    radius: ArrayLike,
    porosity: ArrayLike,
    fluid_density: float,
    viscosity: float,
) -> FloatArray:
    """The drag of Eq. 10 divided by the slip: ``beta`` in kg/s with ``f_f = beta (u - v)``
    (:func:`di_felice_beta` over arrays, broadcast together). This is the form the coupled
    step holds between gas steps."""
    w = positive_array("slip_speed", slip_speed, allow_zero=True)
    r = positive_array("radius", radius)
    eps = _porosity(porosity)
    rho = positive("fluid_density", fluid_density)
    mu = positive("viscosity", viscosity)
    return _beta_ufunc(w, r, eps, rho, mu)


def single_particle_drag(
    slip: ArrayLike, radius: ArrayLike, fluid_density: float, viscosity: float
) -> FloatArray:
    """Drag on an isolated particle, Eq. 11: ``f_f0 = 0.5 c_d0 rho_f pi R**2 |w| w`` in N.

    ``slip`` w = u - v, shape [..., 3] in m/s (gas velocity at the particle less its velocity);
    ``radius`` R in m, broadcast against ``slip[..., 0]``. Zero at zero slip, without NaN.
    """
    return di_felice_drag(slip, radius, 1.0, fluid_density, viscosity)  # eps = 1: Eq. 11


def di_felice_drag(
    slip: ArrayLike,
    radius: ArrayLike,
    porosity: ArrayLike,
    fluid_density: float,
    viscosity: float,
) -> FloatArray:
    """Drag in a suspension, Eq. 10: ``f_f = f_f0 eps**(-chi)`` in N, shape of ``slip``.

    ``porosity`` eps in (0, 1] is the local average porosity around each particle, broadcast
    against ``slip[..., 0]``; other arguments as :func:`single_particle_drag`.
    """
    w = _slip(slip)
    speed = np.sqrt(np.sum(w * w, axis=-1))
    beta = drag_per_slip(speed, radius, porosity, fluid_density, viscosity)
    return beta[..., None] * w  # Eq. 10


def terminal_velocity(
    diameter: float,
    density: float,
    fluid_density: float,
    viscosity: float,
    gravity: float = 9.81,
    porosity: float = 1.0,
    *,
    buoyancy: bool = False,
) -> float:
    """Settling speed v_t (m/s) at which the drag of Eqs. 10-14 balances the weight.

    Solves ``beta(v_t) v_t = m g`` (``m g - rho_f V g`` with ``buoyancy=True``) by Brent's method
    on a bracket that always holds the root. The default leaves buoyancy out because the
    particle equation of motion of the paper, Eq. 4, has weight and drag only (for a particle of
    1000 kg/m^3 in air buoyancy is 0.12 % of the weight). ``diameter`` in m, ``density`` of the
    particle and ``fluid_density`` in kg/m^3, ``viscosity`` in Pa s, ``gravity`` in m/s^2, and
    the ``porosity`` around the particle in (0, 1].
    """
    from scipy.optimize import brentq  # here: scipy.optimize costs a coupled run ~0.3 s to import

    d = positive("diameter", diameter)
    rho_p = positive("density", density)
    rho_f = positive("fluid_density", fluid_density)
    mu = positive("viscosity", viscosity)
    g = positive("gravity", gravity)
    eps = float(_porosity(porosity))
    radius = 0.5 * d
    volume = math.pi * d**3 / 6.0
    net_weight = (rho_p - rho_f if buoyancy else rho_p) * volume * g
    if net_weight <= 0.0:
        raise ValueError(
            f"density must exceed fluid_density when buoyancy is included, got {density!r}"
        )

    def imbalance(speed: float) -> float:
        return di_felice_beta(speed, radius, eps, rho_f, mu) * speed - net_weight

    # beta >= beta_min = 0.5 rho_f pi R^2 (4.8^2 mu_f / (2 rho_f R)) eps^-3.05 at every speed
    # (Eq. 11's root term is at least its zero-slip value; chi >= 3.05 in Eq. 12 and eps <= 1),
    # so drag >= weight at speed = net_weight / beta_min: [0, that speed] brackets the root.
    beta_min = 0.5 * rho_f * math.pi * radius**2 * 4.8**2 * mu / (2.0 * rho_f * radius)
    upper = net_weight / (beta_min * eps**-3.05)
    if imbalance(upper) == 0.0:
        return upper
    return float(brentq(imbalance, 0.0, upper, xtol=1e-14, rtol=1e-13, maxiter=200))
