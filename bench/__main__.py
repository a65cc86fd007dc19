"""``python -m bench``: every Frustum benchmark, printing numbers (no pass/fail)."""

from . import render, transforms

transforms.main([])
render.main([])
