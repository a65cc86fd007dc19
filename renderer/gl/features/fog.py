"""OpenGL's fog (linear, exp, exp2) on |eye z|, after texturing.  The colour, density, start
and end are uniform-only: editing them rebuilds nothing."""

from __future__ import annotations

from dataclasses import dataclass

from OpenGL import GL

from .base import Feature

__all__ = ["FOG"]

_MODES = {"linear": 1, "exp": 2, "exp2": 3}


@dataclass(frozen=True)
class FogKey:
    fog: str = "off"


class Fog(Feature):
    name = "fog"
    chunks = {"fragment_pars": "fog_pars.frag", "fragment_fog": "fog.frag"}
    DEFAULTS = {"FOG": 0}
    OFF = FogKey()

    def key(self, ctx):
        mode = ctx.state["fog_mode"]
        return FogKey(mode) if mode != "off" else None

    def defines(self, key):
        return {"FOG": _MODES[key.fog]}

    def needs_eye(self, key):
        return True

    def bind(self, prog, group, frame):
        st = group.uniform_state()
        GL.glUniform4f(prog.loc("u_fog_color"), *st["fog_color"])
        GL.glUniform3f(prog.loc("u_fog"), st["fog_start"], st["fog_end"], st["fog_density"])


FOG = Fog()
