"""Figures: neural activity, learning curves, reports."""
