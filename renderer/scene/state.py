"""State nodes: ``Material``, ``Light`` and ``RenderState``.

State applies to the subtree below the node and never leaks to siblings: the push/pop
semantics of the course's section 2.2.3, resolved when the render list is built rather than
by the order nodes happen to be drawn in.

* ``Material`` colours everything below it that has no material of its own.  Its defaults are
  the course's ``Material()``; with no material in scope the renderer uses OpenGL's defaults
  (``Material.opengl_default()``).
* ``Light`` lights the subtree of the group it sits in (its siblings and their descendants, and
  its own children); one at the root lights the whole scene, and one under a ``Camera`` is a
  head-light that lights the whole scene from the eye.  Its parameters and defaults are
  ``GL_LIGHT0``'s; the kind (ambient, point, spot, directional) follows from them as in
  OpenGL, and setting ``kind`` adjusts them.
* ``RenderState`` overrides drawing settings (``None`` inherits); ``Scene.settings`` is one with
  every value set, the defaults for the whole scene.
"""

from __future__ import annotations

from .fields import Field, boolean, choice, number, optional, rgba, text, vec
from .node import Node

__all__ = ["Material", "FACES", "Light", "RenderState", "STATE_DEFAULTS", "MATERIAL_PRESETS",
           "UNIFORM_STATE_FIELDS", "BLEND_FACTORS", "ALPHA_FUNCS", "BLEND_PRESETS"]


FACES = ("front_and_back", "front", "back")  # Material.face, as glMaterial's GL_FRONT ...


class Material(Node):
    """Surface reflectances for the lighting equation: ``glMaterial(face, ...)``.

    ``face`` says which materials in scope it sets, as ``glMaterial``'s first argument does:
    ``"front_and_back"`` (the default) both, ``"front"`` only the front one (the course's
    ``Material::render`` calls ``glMaterialfv(GL_FRONT, ...)``), ``"back"`` only the back one.
    The back material is used only for back faces with two-sided lighting on
    (``GL_LIGHT_MODEL_TWO_SIDE``: the ``two_sided`` setting); otherwise every face is lit with
    the front material, as in OpenGL."""

    kind = "material"
    ambient = Field((0.11, 0.06, 0.11, 1.0), rgba)
    diffuse = Field((0.43, 0.47, 0.54, 1.0), rgba)
    specular = Field((0.33, 0.33, 0.52, 1.0), rgba)
    emission = Field((0.0, 0.0, 0.0, 0.0), rgba)
    shininess = Field(10.0, number(0.0, 128.0), "specular exponent, 0 to 128 as in OpenGL")
    # glMaterial's face: which of the front and back materials in scope this one replaces;
    # the back material lights back faces when two-sided lighting is on (and nothing otherwise)
    face = Field("front_and_back", choice(*FACES),
                 "glMaterial's face: front, back or front_and_back (the back material lights "
                 "back faces when two-sided lighting is on)")
    # an imported glTF material's metallic-roughness factors (canonical JSON, see
    # renderer.interchange.pbr): export writes them back unchanged while the colours above are
    # still the ones they were mapped to
    pbr = Field(None, optional(text), "the glTF PBR factors this material was imported from (JSON)")

    @classmethod
    def opengl_default(cls, name: str = "OpenGL default") -> Material:
        return cls(name, ambient=(0.2, 0.2, 0.2, 1.0), diffuse=(0.8, 0.8, 0.8, 1.0),
                   specular=(0.0, 0.0, 0.0, 1.0), emission=(0.0, 0.0, 0.0, 1.0), shininess=0.0)

    @classmethod
    def preset(cls, key: str, name: str | None = None) -> Material:
        if key not in MATERIAL_PRESETS:
            raise ValueError(f"unknown material preset {key!r} (known: {', '.join(MATERIAL_PRESETS)})")
        a, d, s, sh = MATERIAL_PRESETS[key]
        return cls(name or key.capitalize(), ambient=a, diffuse=d, specular=s, shininess=sh)

    _owner = None  # the Geometry whose own material this is, if any

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        """Every reflectance is a uniform: editing one never rebuilds a render list (the face
        changes which materials are in scope: that does)."""
        return field not in ("visible", "face")

    def applied(self, front, back) -> tuple:
        """The (front, back) materials in scope below this one, given those above it
        (``front``/``back``: Material nodes, or None for OpenGL's default)."""
        return (self if self.face != "back" else front, self if self.face != "front" else back)

    def _changed(self, what: str) -> None:
        super()._changed(what)
        if self._owner is not None:
            self._owner._changed("material." + what)

    def values(self) -> tuple:
        return (self.ambient, self.diffuse, self.specular, self.emission, self.shininess)


# The classic material table (ambient, diffuse, specular, shininess 0-128), as offered by the
# light/material tutors the course points to.
MATERIAL_PRESETS = {
    "brass": ((0.329412, 0.223529, 0.027451, 1), (0.780392, 0.568627, 0.113725, 1),
              (0.992157, 0.941176, 0.807843, 1), 27.8974),
    "bronze": ((0.2125, 0.1275, 0.054, 1), (0.714, 0.4284, 0.18144, 1),
               (0.393548, 0.271906, 0.166721, 1), 25.6),
    "polished bronze": ((0.25, 0.148, 0.06475, 1), (0.4, 0.2368, 0.1036, 1),
                        (0.774597, 0.458561, 0.200621, 1), 76.8),
    "chrome": ((0.25, 0.25, 0.25, 1), (0.4, 0.4, 0.4, 1), (0.774597, 0.774597, 0.774597, 1), 76.8),
    "copper": ((0.19125, 0.0735, 0.0225, 1), (0.7038, 0.27048, 0.0828, 1),
               (0.256777, 0.137622, 0.086014, 1), 12.8),
    "gold": ((0.24725, 0.1995, 0.0745, 1), (0.75164, 0.60648, 0.22648, 1),
             (0.628281, 0.555802, 0.366065, 1), 51.2),
    "pewter": ((0.10588, 0.058824, 0.113725, 1), (0.427451, 0.470588, 0.541176, 1),
               (0.3333, 0.3333, 0.521569, 1), 9.84615),
    "silver": ((0.19225, 0.19225, 0.19225, 1), (0.50754, 0.50754, 0.50754, 1),
               (0.508273, 0.508273, 0.508273, 1), 51.2),
    "emerald": ((0.0215, 0.1745, 0.0215, 1), (0.07568, 0.61424, 0.07568, 1),
                (0.633, 0.727811, 0.633, 1), 76.8),
    "jade": ((0.135, 0.2225, 0.1575, 1), (0.54, 0.89, 0.63, 1), (0.316228, 0.316228, 0.316228, 1), 12.8),
    "obsidian": ((0.05375, 0.05, 0.06625, 1), (0.18275, 0.17, 0.22525, 1),
                 (0.332741, 0.328634, 0.346435, 1), 38.4),
    "pearl": ((0.25, 0.20725, 0.20725, 1), (1.0, 0.829, 0.829, 1), (0.296648, 0.296648, 0.296648, 1), 11.264),
    "ruby": ((0.1745, 0.01175, 0.01175, 1), (0.61424, 0.04136, 0.04136, 1),
             (0.727811, 0.626959, 0.626959, 1), 76.8),
    "turquoise": ((0.1, 0.18725, 0.1745, 1), (0.396, 0.74151, 0.69102, 1),
                  (0.297254, 0.30829, 0.306678, 1), 12.8),
    "black plastic": ((0.0, 0.0, 0.0, 1), (0.01, 0.01, 0.01, 1), (0.5, 0.5, 0.5, 1), 32.0),
    "black rubber": ((0.02, 0.02, 0.02, 1), (0.01, 0.01, 0.01, 1), (0.4, 0.4, 0.4, 1), 10.0),
}


def _cutoff(value, label):
    v = number(0.0, 180.0)(value, label)
    if 90.0 < v < 180.0:
        raise ValueError(f"{label}: spot cutoff must be in [0, 90] or exactly 180, got {v:g}")
    return v


class Light(Node):
    """An OpenGL light; ``position`` is homogeneous (w = 0: directional) and is transformed by
    the modelview matrix current where the node sits in the graph."""

    kind = "light"
    enabled = Field(True, boolean)
    position = Field((0.0, 0.0, 1.0, 0.0), vec(4), "homogeneous; w = 0 is a direction")
    ambient = Field((0.0, 0.0, 0.0, 1.0), rgba)
    diffuse = Field((1.0, 1.0, 1.0, 1.0), rgba)
    specular = Field((1.0, 1.0, 1.0, 1.0), rgba)
    constant_attenuation = Field(1.0, number(0.0))
    linear_attenuation = Field(0.0, number(0.0))
    quadratic_attenuation = Field(0.0, number(0.0))
    spot_direction = Field((0.0, 0.0, -1.0), vec(3))
    spot_exponent = Field(0.0, number(0.0, 128.0))
    spot_cutoff = Field(180.0, _cutoff, "degrees; 180 is not a spot")

    KINDS = ("ambient", "point", "spot", "directional")

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        """Colours, attenuation and the spot's direction and exponent are uniforms; being on,
        the position (w = 0 or not) and the cutoff (a spot or not) change the program."""
        return field not in ("enabled", "position", "spot_cutoff", "visible")

    def _check_consistency(self) -> None:
        if self.position[3] != 0.0 and self.constant_attenuation == 0 and \
                self.linear_attenuation == 0 and self.quadratic_attenuation == 0:
            raise ValueError(f"Light '{self.name}': all three attenuation factors are 0")

    @property
    def light_kind(self) -> str:
        """What OpenGL's parameters make this light: ambient, directional, spot or point."""
        black = (0.0, 0.0, 0.0)
        if self.diffuse[:3] == black and self.specular[:3] == black:
            return "ambient"
        if self.position[3] == 0.0:
            return "directional"
        return "spot" if self.spot_cutoff != 180.0 else "point"

    def set_kind(self, kind: str) -> None:
        """Adjust the parameters so that ``light_kind == kind``."""
        if kind not in self.KINDS:
            raise ValueError(f"Light kind {kind!r} is not one of {', '.join(self.KINDS)}")
        x, y, z, w = self.position
        if kind == "ambient":
            self.diffuse = (0.0, 0.0, 0.0, 1.0)
            self.specular = (0.0, 0.0, 0.0, 1.0)
            if self.ambient[:3] == (0.0, 0.0, 0.0):
                self.ambient = (0.2, 0.2, 0.2, 1.0)
            return
        if self.light_kind == "ambient":
            self.diffuse = self.specular = (1.0, 1.0, 1.0, 1.0)
        if kind == "directional":
            self.position = (x, y, z, 0.0)
            self.spot_cutoff = 180.0
        else:
            self.position = (x, y, z, 1.0 if w == 0 else w)
            self.spot_cutoff = 180.0 if kind == "point" else min(self.spot_cutoff, 45.0)


_POLY = choice("fill", "line", "point")
_SHADE = choice("flat", "gouraud", "phong")
_CULL = choice("none", "back", "front", "front_and_back")
_FOG = choice("off", "linear", "exp", "exp2")
# glBlendFunc's factors, in snake_case; GL_SRC_ALPHA_SATURATE is a source factor only (as in
# OpenGL 2.1 and 3.3 core)
BLEND_FACTORS = ("zero", "one", "src_color", "one_minus_src_color", "dst_color",
                 "one_minus_dst_color", "src_alpha", "one_minus_src_alpha", "dst_alpha",
                 "one_minus_dst_alpha", "constant_color", "one_minus_constant_color",
                 "constant_alpha", "one_minus_constant_alpha", "src_alpha_saturate")
# glAlphaFunc's comparisons; "always" (OpenGL's default) is the test off
ALPHA_FUNCS = ("always", "never", "less", "equal", "lequal", "greater", "notequal", "gequal")

# name -> (scene default, validator)
STATE_FIELDS = {
    "polygon_mode": ("fill", _POLY),
    "shading": ("gouraud", _SHADE),
    "cull": ("none", _CULL),
    "depth_test": (True, boolean),
    "lighting": (True, boolean),
    "specular_model": ("blinn", choice("blinn", "phong")),
    "two_sided": (False, boolean),
    "local_viewer": (False, boolean),
    "color_material": (False, boolean),
    "global_ambient": ((0.2, 0.2, 0.2, 1.0), rgba),
    "fog_mode": ("off", _FOG),
    "fog_color": ((0.0, 0.0, 0.0, 0.0), rgba),
    "fog_density": (1.0, number(0.0)),
    "fog_start": (0.0, number()),
    "fog_end": (1.0, number()),
    "clear_color": ((0.0, 0.0, 0.0, 1.0), rgba),
    "point_size": (1.0, number(0.0, 64.0, lo_open=True)),
    "line_width": (1.0, number(0.0, 64.0, lo_open=True)),
    # blending and the per-fragment tests, with OpenGL's defaults (glBlendFunc(GL_ONE,
    # GL_ZERO), glBlendColor(0, 0, 0, 0), glAlphaFunc(GL_ALWAYS, 0), glDepthMask(GL_TRUE))
    "blend": (False, boolean),
    "blend_src": ("one", choice(*BLEND_FACTORS)),
    "blend_dst": ("zero", choice(*BLEND_FACTORS[:-1])),
    "blend_color": ((0.0, 0.0, 0.0, 0.0), rgba),
    "alpha_test": ("always", choice(*ALPHA_FUNCS)),
    "alpha_ref": (0.0, number(0.0, 1.0)),
    "depth_write": (True, boolean),
}
STATE_DEFAULTS = {k: v[0] for k, v in STATE_FIELDS.items()}
# the RenderState fields that only set uniforms or GL state; the others change the program or
# the render list.  Of the blending fields, ``blend`` rebuilds the list (it decides whether a
# draw is opaque or transparent, drawn after the opaque ones, back to front) and
# ``alpha_test`` changes the program (the comparison is compiled in); the factors, the blend
# colour, the alpha reference and the depth mask are GL state or a uniform, set per draw.
UNIFORM_STATE_FIELDS = frozenset(("global_ambient", "fog_color", "fog_density", "fog_start",
                                  "fog_end", "clear_color", "point_size", "line_width", "name",
                                  "blend_src", "blend_dst", "blend_color", "alpha_ref",
                                  "depth_write"))


# (blend_src, blend_dst) of the usual glBlendFunc settings, as a panel offers them
BLEND_PRESETS = {
    "translucent (src alpha, 1 - src alpha)": ("src_alpha", "one_minus_src_alpha"),
    "additive (one, one)": ("one", "one"),
    "additive by alpha (src alpha, one)": ("src_alpha", "one"),
    "multiply (dst color, zero)": ("dst_color", "zero"),
    "premultiplied (one, 1 - src alpha)": ("one", "one_minus_src_alpha"),
    "off (one, zero)": ("one", "zero"),
}


class RenderState(Node):
    """Drawing settings for a subtree; each field is ``None`` (inherit) or a value.

    ``lighting`` set to False draws the subtree with its colours only, as with
    ``glDisable(GL_LIGHTING)``; with lighting on and no light in scope, only emission and
    global ambient light it, as in OpenGL.

    ``blend`` on makes the subtree's geometry transparent: drawn after every opaque draw,
    farthest first (by the eye-space depth of each instance's bounding-box centre), with
    ``glBlendFunc(blend_src, blend_dst)``; the alpha is OpenGL's (the diffuse alpha when lit,
    the colour's or vertex colour's when not, then the texture environment's).
    ``alpha_test`` discards fragments whose alpha fails the comparison with ``alpha_ref``
    (``glAlphaFunc``); ``depth_write`` False is ``glDepthMask(GL_FALSE)``.
    """

    kind = "render_state"
    locals().update({k: Field(None, optional(chk)) for k, (_, chk) in STATE_FIELDS.items()})

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        return field in UNIFORM_STATE_FIELDS

    def overrides(self) -> dict:
        return {k: getattr(self, k) for k in STATE_FIELDS if getattr(self, k) is not None}

    @classmethod
    def defaults(cls, name: str = "Scene settings") -> RenderState:
        return cls(name, **STATE_DEFAULTS)
