"""The skeleton's own switches: the shading model (flat, Gouraud, Phong), i.e. which varyings
carry the colour.  The per-frame switches (lighting in world space when the view is rigid,
``mat3(model)`` for normals when every instance is a rotation times a uniform scale) live in
``ProgramKey`` itself; the frame uniforms (view, projection) are set by the main pass."""

from __future__ import annotations

from dataclasses import dataclass

from .base import Feature

__all__ = ["CORE", "CoreKey"]

_SHADING = {"flat": 0, "gouraud": 1, "phong": 2}


@dataclass(frozen=True)
class CoreKey:
    shading: str = "gouraud"


class Core(Feature):
    name = "core"
    DEFAULTS = {"SHADING": 1}
    OFF = CoreKey()

    def key(self, ctx):
        return CoreKey(ctx.state["shading"])

    def defines(self, key):
        return {"SHADING": _SHADING[key.shading]}


CORE = Core()
