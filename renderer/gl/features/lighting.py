"""Fixed-function lighting (OpenGL 2.1, section 2.14.1): the material, the global ambient
light and up to ``MAX_LIGHTS`` lights, per vertex (flat, Gouraud) or per fragment (Phong).

The key holds what changes the code (how many lights, positional or spot lights present, the
specular model, local viewer, two-sided, colour material); the reflectances, light colours and
attenuation are uniform-only and are read from the nodes at ``bind``, which also makes the
products of material and light colours that do not vary per vertex (as Mesa's fixed-function
shaders do; see ``shaders/chunks/lighting.glsl``).

With two-sided lighting (``GL_LIGHT_MODEL_TWO_SIDE``) back faces are lit with the back material
(``Material.face``; ``DrawGroup.back_material``) and the normal reversed, as OpenGL does: its
base colour, shininess and light products are the ``u_back_*`` uniforms, set whether or not it
differs from the front one (the same program either way, so a back material's colours are
uniform-only edits too)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OpenGL import GL

from .base import Feature

__all__ = ["LIGHTING", "LightingKey", "MAX_LIGHTS"]

MAX_LIGHTS = 8


@dataclass(frozen=True)
class LightingKey:
    lighting: bool = True
    lights: int = 0
    specular_model: str = "blinn"
    local_viewer: bool = False
    two_sided: bool = False
    color_material: bool = False
    positional: bool = False  # some light has w != 0 (attenuation, a direction per vertex)
    spots: bool = False  # some light is a spot


class Lighting(Feature):
    name = "lighting"
    chunks = {"vertex_pars": "lighting.glsl", "vertex_lighting": "lighting.vert",
              "fragment_pars": "lighting.glsl", "fragment_lighting": "lighting.frag"}
    DEFAULTS = {"LIGHTING": 0, "NUM_LIGHTS": 0, "SPECULAR_PHONG": 0, "LOCAL_VIEWER": 0,
                "TWO_SIDED": 0, "COLOR_MATERIAL": 0, "POSITIONAL": 0, "SPOTS": 0}
    OFF = LightingKey(lighting=False)

    def key(self, ctx):
        st = ctx.state
        if not st["lighting"] or ctx.mesh.normals is None:
            return None
        lights = ctx.lights
        return LightingKey(
            lights=len(lights),
            specular_model=st["specular_model"],
            local_viewer=st["local_viewer"],
            two_sided=st["two_sided"],
            color_material=st["color_material"],
            positional=any(li.position[3] != 0.0 for li in lights),
            spots=any(li.spot_cutoff != 180.0 for li in lights),
        )

    def defines(self, key):
        return {"LIGHTING": 1, "NUM_LIGHTS": key.lights,
                "SPECULAR_PHONG": int(key.specular_model == "phong"),
                "LOCAL_VIEWER": int(key.local_viewer), "TWO_SIDED": int(key.two_sided),
                "COLOR_MATERIAL": int(key.color_material), "POSITIONAL": int(key.positional),
                "SPOTS": int(key.spots)}

    def needs_eye(self, key):
        return key.positional or key.local_viewer

    def attributes(self, key):
        return ("normal",)

    def bind(self, prog, group, frame):
        c = group.__dict__.get("_lighting_bind")
        if c is None or c[0] != frame.number:  # (the painter binds a group many times a frame)
            c = group._lighting_bind = (frame.number, *self._values(group, frame))
        _, base, ga, shininess, block, back = c
        GL.glUniform4f(prog.loc("u_base"), *base)
        GL.glUniform4f(prog.loc("u_global_ambient"), *ga)
        GL.glUniform1f(prog.loc("u_shininess"), shininess)
        if block is not None:
            GL.glUniform4fv(prog.loc("u_lights"), len(block), block)
        if back is not None:  # two-sided: the back material's (glMaterial(GL_BACK, ...))
            back_base, back_shininess, back_rows = back
            GL.glUniform4f(prog.loc("u_back_base"), *back_base)
            GL.glUniform1f(prog.loc("u_back_shininess"), back_shininess)
            if back_rows is not None:
                GL.glUniform4fv(prog.loc("u_back_lights"), len(back_rows), back_rows)

    @staticmethod
    def _values(group, frame):
        """This frame's uniforms of ``group``: the base colour, the global ambient, the
        shininess and the lights' rows (their colours times the material's); with two-sided
        lighting also the back material's base, shininess and (ambient, diffuse, specular)
        rows, else None."""
        ga = group.uniform_state()["global_ambient"]
        key = group.program.part("lighting")
        block = None
        if group.lights:
            block = np.concatenate([frame.eye_lights[li] for li in group.lights])
        raw = None if block is None or not key.two_sided else block.reshape(-1, 7, 4)[:, 1:4].copy()
        base, shininess = _material_rows(group.material, ga, key.color_material,
                                         None if block is None else block.reshape(-1, 7, 4)[:, 1:4])
        back = None
        if key.two_sided:
            back_base, back_shininess = _material_rows(group.back_material, ga, key.color_material, raw)
            back = (back_base, back_shininess, None if raw is None else raw.reshape(-1, 4))
        return base, ga, shininess, block, back


def _material_rows(material, ga, color_material: bool, rows):
    """The base colour and shininess of ``material``; multiplies the lights' (ambient, diffuse,
    specular) ``rows`` ((n, 3, 4), in place; None: no lights) by its reflectances."""
    a, d, s, e, shininess = material
    if color_material:  # a_cm = d_cm = the colour, multiplied in the shader
        base = (e[0], e[1], e[2], 1.0)
    else:
        base = tuple(e[i] + a[i] * ga[i] for i in range(3)) + (d[3],)
    if rows is not None:
        if not color_material:
            rows[:, 0, :3] *= np.asarray(a[:3], np.float32)
            rows[:, 1, :3] *= np.asarray(d[:3], np.float32)
        rows[:, 2, :3] *= np.asarray(s[:3], np.float32)
    return base, shininess


LIGHTING = Lighting()
