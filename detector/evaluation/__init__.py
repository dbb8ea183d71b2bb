"""Evaluation as the paper does it: SOC curves, zero-false-alarm windows and ranges, baselines."""
