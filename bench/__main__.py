"""``python -m bench``: every Frustum benchmark, printing numbers (no pass/fail)."""

from . import render, selection, transforms

transforms.main([])
render.main([])
selection.main([])
