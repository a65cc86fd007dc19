"""Frustum's resources (icons), shipped as package data so ``pip install .`` and the bundle have them."""

from importlib import resources as _res

__all__ = ["path"]


def path(*parts: str):
    """A ``Traversable`` for a resource file, e.g. ``path("icons", "frustum.png")``."""
    return _res.files(__name__).joinpath(*parts)
