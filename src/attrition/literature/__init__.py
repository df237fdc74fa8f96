"""The literature series of Figs. 1-2 of Lim & Wang (2005): :mod:`.records` (one metadata
record per series, with its provenance), :mod:`.digitise` (digitised points, or the paper's
reported curve while a series has none, as a series file).
"""
