"""Shader features: each one a small module, composed into one skeleton shader.

A feature (lighting, fog, vertex colour, texturing, the alpha test; later bump maps, shadows,
billboards) is an object with

* ``name`` and ``chunks``: GLSL files (in ``shaders/chunks``) included at the named points of
  the skeleton shaders ``scene.vert``/``scene.frag`` (``#pragma frustum POINT`` lines), the way
  three.js builds ``meshphong`` from named chunks;
* ``key(ctx)``: its part of the program key, computed from the resolved state, the mesh and
  the nodes in scope when the render list is built (``None``: the feature is off for this draw
  and contributes no code);
* ``defines(key)``: the ``#define`` switches its chunks are compiled with;
* ``needs_eye(key)`` / ``attributes(key)``: whether it reads the eye-space position, and which
  vertex attributes it reads (the vertex layout of the VAO);
* ``bind(prog, group, frame)``: sets its uniforms and samplers for one draw group, reading
  uniform-only values live from the nodes (a material colour dragged on a slider changes no
  key and rebuilds nothing), and asks ``frame.gpu`` (the one GL cache) for GPU resources.

``ProgramKey`` is the tuple of the active features' keys plus the per-frame part (the view is
rigid, the instances' normal matrices are rotations); programs are cached by it.  Adding a
feature adds a module and its chunks, and one entry in ``FEATURES``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

from .alpha import ALPHA
from .core import CORE
from .fog import FOG
from .lighting import LIGHTING
from .points import POINTS
from .texture import TEXTURE
from .vertex_color import VERTEX_COLOR

__all__ = ["FEATURES", "ProgramKey", "BuildContext", "program_key"]

# in the order their chunks are included at each point (lighting before texturing before fog,
# then the alpha test, as in the fixed-function pipeline)
FEATURES = (CORE, VERTEX_COLOR, LIGHTING, TEXTURE, FOG, ALPHA, POINTS)
_BY_NAME = {f.name: f for f in FEATURES}
_DEFAULTS = {k: v for f in FEATURES for k, v in f.DEFAULTS.items()}


@dataclass(frozen=True)
class BuildContext:
    """What a feature's ``key`` may look at for one geometry instance."""

    state: dict  # the resolved RenderState values
    mesh: object  # MeshData
    lights: tuple  # the Light nodes in scope
    material: object  # the Material node in scope (or the geometry's own), or None
    texture: object  # the Texture node in scope (or the geometry's own), or None
    overrides: dict  # the viewport's display overrides (texture_debug, ...)


@dataclass(frozen=True)
class ProgramKey:
    """The features a program is compiled with: ``((name, key), ...)`` of the active features,
    and the per-frame switches ``world_space`` and ``rigid_normals``."""

    parts: tuple
    world_space: bool = False
    rigid_normals: bool = False

    def part(self, name: str):
        for n, k in self.parts:
            if n == name:
                return k
        return None

    def __getattr__(self, name):  # key.lighting, key.fog ... as the features name them
        if name.startswith("_"):
            raise AttributeError(name)
        for _name, k in self.parts:
            if hasattr(k, name):
                return getattr(k, name)
        for f in FEATURES:  # a feature that is off answers with its off values
            if hasattr(f.OFF, name):
                return getattr(f.OFF, name)
        raise AttributeError(f"ProgramKey has no {name!r}")

    def features(self):
        """``[(feature, its key), ...]`` of the active features, in order."""
        return self._features

    @cached_property
    def _features(self):
        return [(_BY_NAME[n], k) for n, k in self.parts]

    @cached_property
    def layout(self) -> tuple[str, ...]:
        """The vertex layout (``attributes``), computed once per key."""
        return self.attributes()

    @property
    def needs_eye_position(self) -> bool:
        return any(f.needs_eye(k) for f, k in self.features())

    def attributes(self) -> tuple[str, ...]:
        """The vertex attributes the program reads besides the position: its vertex layout."""
        out = set()
        for f, k in self.features():
            out |= set(f.attributes(k))
        return tuple(sorted(out))

    def defines(self) -> dict[str, int]:
        d = dict(_DEFAULTS)
        d.update(WORLD_SPACE=int(self.world_space), RIGID_NORMALS=int(self.rigid_normals),
                 NEEDS_EYE=int(self.needs_eye_position))
        for f, k in self.features():
            d.update(f.defines(k))
        return d

    def chunks(self) -> dict[str, list[str]]:
        """Point name -> chunk files, in feature order."""
        out: dict[str, list[str]] = {}
        for f, _k in self.features():
            for point, file in f.chunks.items():
                out.setdefault(point, []).append(file)
        return out

    def for_frame(self, world_space: bool, rigid_normals: bool) -> ProgramKey:
        return replace(self, world_space=world_space, rigid_normals=rigid_normals)


def program_key(ctx: BuildContext) -> ProgramKey:
    parts = []
    for f in FEATURES:
        k = f.key(ctx)
        if k is not None:
            parts.append((f.name, k))
    return ProgramKey(tuple(parts))
