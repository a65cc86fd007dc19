"""``python -m bench``: every Frustum benchmark, printing numbers (no pass/fail)."""

from . import edits, load, render, selection, transforms

transforms.main([])
load.main([])
render.main([])
selection.main([])
edits.main([])
