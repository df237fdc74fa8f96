"""Figures of the stability atlas: one module per atlas of :mod:`attrition.stability`, of the
same name, each with ``plot(ds: xarray.Dataset) -> matplotlib.figure.Figure`` drawing the
measured failure boundary and the guard on one picture."""
