"""Figures: each a function of result Datasets that returns a matplotlib Figure (Agg backend)."""
