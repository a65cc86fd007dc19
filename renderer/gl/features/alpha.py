"""The alpha test (``glAlphaFunc``): a fragment whose alpha fails the comparison with the
reference is discarded, after texturing and fog, as OpenGL's per-fragment alpha test does.

The comparison is part of the key (compiled in: ``ALPHA_TEST`` picks it; "always" is the test
off and contributes no code); the reference ``alpha_ref`` is a uniform, so dragging it rebuilds
nothing.  As in fixed-function OpenGL the fragment's alpha is clamped to [0, 1] (colours are
clamped before the per-fragment operations) and the comparison is made in the colour buffer's
precision: OpenGL 2.1 (section 4.1.4) converts the reference to fixed point, and Mesa's
llvmpipe compares alpha and reference as 8-bit values on an RGBA8 buffer, so a texel of alpha
128/255 fails ``greater 0.5`` (0.5 is 128 too).  The framebuffers here are RGBA8.
The chunk goes at the ``fragment_fog`` point after fog's (the skeleton has no later point; fog
never changes alpha)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from OpenGL import GL

from .base import Feature

__all__ = ["ALPHA", "AlphaKey", "ALPHA_TESTS"]

# glAlphaFunc's functions (renderer.scene.state.ALPHA_FUNCS) -> the chunk's ALPHA_TEST
ALPHA_TESTS = {"never": 1, "less": 2, "equal": 3, "lequal": 4, "greater": 5, "notequal": 6,
               "gequal": 7}


@dataclass(frozen=True)
class AlphaKey:
    alpha_test: str = "always"


class AlphaTest(Feature):
    name = "alpha"
    chunks = {"fragment_pars": "alpha_pars.frag", "fragment_fog": "alpha.frag"}
    DEFAULTS = {"ALPHA_TEST": 0}
    OFF = AlphaKey()

    def key(self, ctx):
        mode = ctx.state["alpha_test"]
        return AlphaKey(mode) if mode != "always" else None

    def defines(self, key):
        return {"ALPHA_TEST": ALPHA_TESTS[key.alpha_test]}

    def bind(self, prog, group, frame):
        ref = min(max(float(group.uniform_state()["alpha_ref"]), 0.0), 1.0)
        GL.glUniform1f(prog.loc("u_alpha_ref"), math.floor(ref * 255.0 + 0.5))


ALPHA = AlphaTest()
