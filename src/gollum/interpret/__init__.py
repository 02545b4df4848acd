"""Interpretation and modification of trained networks (paper §Interpretation and Modification)."""
