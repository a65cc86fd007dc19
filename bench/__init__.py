"""Frustum's benchmarks: ``python -m bench`` (or ``make bench``) runs them all and prints numbers."""
