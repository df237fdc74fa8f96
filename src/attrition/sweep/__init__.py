"""The sweep: what sets D (the paper's closing conjecture, tested).

Developed flow and bend at every superficial gas velocity x restitution coefficient x seed of the
``sweep`` config section; :mod:`attrition.sweep.summary` gathers each run's D estimators and the
flow and impact quantities D might depend on into one Dataset with dimensions (velocity,
restitution, seed); :mod:`attrition.sweep.laws` fits candidate laws of D (power, threshold,
activation) by AIC, the share of the variance of log D each candidate explains, and the gas
velocity that best reproduces the paper's three D values.
"""
