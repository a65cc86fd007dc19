"""From a scene to draw groups: visibility, inherited state, lights in scope, instancing.

This module makes no GL call.  It walks the flattened instances of ``WorldCache`` in preorder
(skipping hidden subtrees and the inactive children of a Switch), resolves the state each
geometry inherits (nearest ``RenderState`` values, nearest ``Material`` or the geometry's own,
the lights whose scope covers it), and groups draws that share mesh, material, state and
lights into one ``DrawGroup`` drawn instanced with per-instance matrices and colours.

Groups are sorted by program, then material, then mesh, so that state changes are few.  The
list is rebuilt only when the scene's topology or state changes; a change of matrices only
refreshes each group's instance data (``instance_data``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import math as fm
from ..scene.state import STATE_DEFAULTS, Material

__all__ = ["DrawGroup", "RenderList", "build_render_list", "MAX_LIGHTS", "ProgramKey"]

MAX_LIGHTS = 8
_GL_DEFAULT_MATERIAL = Material.opengl_default().values()


@dataclass(frozen=True)
class ProgramKey:
    """The features a shader program is compiled for; programs are cached by this key."""

    shading: str = "gouraud"  # flat | gouraud | phong
    lighting: bool = True
    lights: int = 0
    specular_model: str = "blinn"
    local_viewer: bool = False
    two_sided: bool = False
    color_material: bool = False
    vertex_colors: bool = False
    fog: str = "off"
    positional: bool = False  # some light has w != 0 (attenuation, a direction per vertex)
    spots: bool = False  # some light is a spot
    world_space: bool = False  # light in world coordinates (the view is rigid: same result)
    rigid_normals: bool = False  # no instance has non-uniform scale or shear: mat3(model) will do

    @property
    def needs_eye_position(self) -> bool:
        return self.lighting and (self.positional or self.local_viewer) or self.fog != "off"

    def defines(self) -> dict[str, int]:
        return {
            "SHADING": {"flat": 0, "gouraud": 1, "phong": 2}[self.shading],
            "LIGHTING": int(self.lighting),
            "NUM_LIGHTS": self.lights if self.lighting else 0,
            "SPECULAR_PHONG": int(self.specular_model == "phong"),
            "LOCAL_VIEWER": int(self.local_viewer),
            "TWO_SIDED": int(self.two_sided),
            "COLOR_MATERIAL": int(self.color_material),
            "VERTEX_COLORS": int(self.vertex_colors),
            "FOG": {"off": 0, "linear": 1, "exp": 2, "exp2": 3}[self.fog],
            "POSITIONAL": int(self.positional),
            "SPOTS": int(self.spots),
            "NEEDS_EYE": int(self.needs_eye_position),
            "WORLD_SPACE": int(self.world_space),
            "RIGID_NORMALS": int(self.rigid_normals),
        }


@dataclass
class DrawGroup:
    mesh: object  # MeshData
    material: tuple  # (ambient, diffuse, specular, emission, shininess)
    state: tuple  # sorted (name, value) pairs of the resolved RenderState
    lights: tuple[int, ...]  # instance indices of the lights in scope
    program: ProgramKey
    instances: list[int] = field(default_factory=list)  # instance indices into WorldCache
    colors: list[tuple] = field(default_factory=list)  # the Geometry colour per instance
    node_ids: list[str] = field(default_factory=list)

    @property
    def settings(self) -> dict:
        return dict(self.state)

    def rigid_normals(self, world: np.ndarray) -> bool:
        """True when every instance's 3x3 is a rotation times a uniform scale (no shear), so the
        model matrix itself transforms normals correctly up to length."""
        a = world[self._index()][:, :3, :3]
        g = a @ a.transpose(0, 2, 1)
        s = np.trace(g, axis1=1, axis2=2) / 3.0
        return bool(
            np.allclose(g, s[:, None, None] * np.eye(3), rtol=0, atol=1e-9 * max(1.0, float(s.max())))
            and (np.linalg.det(a) > 0).all()
        )

    def _index(self) -> np.ndarray:
        if getattr(self, "_idx", None) is None or len(self._idx) != len(self.instances):
            self._idx = np.asarray(self.instances, dtype=np.int64)
            self._colors = np.asarray(self.colors, dtype=np.float32).reshape(-1, 4)
        return self._idx

    def instance_data(self, world: np.ndarray) -> np.ndarray:
        """``(k, 29)`` float32: model matrix (column-major), normal matrix (column-major), colour."""
        w = world[self._index()]
        k = len(w)
        out = np.empty((k, 29), dtype=np.float32)
        out[:, :16] = w.transpose(0, 2, 1).reshape(k, 16)
        out[:, 16:25] = fm.cofactor_normal_matrix(w).transpose(0, 2, 1).reshape(k, 9)
        out[:, 25:29] = self._colors
        return out


@dataclass
class RenderList:
    groups: list[DrawGroup]
    lights: list[int]  # every enabled light instance in the scene
    nodes_visited: int
    lights_dropped: int = 0  # lights beyond MAX_LIGHTS for some geometry


def _light_scopes(cache, visible: np.ndarray):
    """For each enabled, visible light instance: the instance range it lights."""
    out = []
    for i, node in enumerate(cache.nodes):
        if node.kind != "light" or not node.enabled or not visible[i]:
            continue
        p = int(cache.parent[i])
        if p < 0:
            out.append((i, 0, len(cache.nodes)))
        elif cache.nodes[p].kind == "camera":  # a head-light lights the whole scene
            out.append((i, 0, len(cache.nodes)))
        else:
            out.append((i, p, int(cache.end[p])))
    return out


def _visibility(cache) -> np.ndarray:
    n = len(cache.nodes)
    visible = np.ones(n, dtype=bool)
    i = 0
    nodes, parent, end = cache.nodes, cache.parent, cache.end
    while i < n:
        node = nodes[i]
        p = int(parent[i])
        hidden = not node.visible or (
            p >= 0 and nodes[p].kind == "switch" and node not in nodes[p].children_to_draw()
        )
        if hidden or (p >= 0 and not visible[p]):
            visible[i : end[i]] = False
            i = int(end[i])
            continue
        i += 1
    return visible


def build_render_list(scene, overrides: dict | None = None) -> RenderList:
    """Draw groups for ``scene``; ``overrides`` (a viewport's display toggles such as
    ``polygon_mode``) beat every RenderState in the scene, without changing the scene."""
    cache = scene.cache
    overrides = dict(overrides or {})
    cache.update()
    nodes, end = cache.nodes, cache.end
    n = len(nodes)
    visible = _visibility(cache)
    scopes = _light_scopes(cache, visible)
    base_state = dict(STATE_DEFAULTS)
    base_state.update(scene.settings.overrides())
    base_state.update(overrides)
    # scope stack entries: (end, state dict, state as a sorted tuple, material values)
    stack: list[tuple[int, dict, tuple, tuple | None]] = [
        (n, base_state, tuple(sorted(base_state.items())), None)
    ]
    groups: dict[tuple, DrawGroup] = {}
    visited = dropped = 0
    for i in range(n):
        if not visible[i]:
            continue
        visited += 1
        while stack[-1][0] <= i:
            stack.pop()
        _, state, st, material = stack[-1]
        node = nodes[i]
        kind = node.kind
        if kind == "render_state":
            ov = {k: v for k, v in node.overrides().items() if k not in overrides}
            if ov:
                new = {**state, **ov}
                stack.append((int(end[i]), new, tuple(sorted(new.items())), material))
        elif kind == "material":
            stack.append((int(end[i]), state, st, node.values()))
        elif kind == "geometry":
            mesh = node.mesh
            mat = node.material.values() if node.material is not None else (material or _GL_DEFAULT_MATERIAL)
            lights = tuple(li for li, lo, hi in scopes if lo <= i < hi)
            if len(lights) > MAX_LIGHTS:
                dropped += len(lights) - MAX_LIGHTS
                lights = lights[:MAX_LIGHTS]
            lit = bool(state["lighting"]) and mesh.normals is not None
            key_prog = ProgramKey(
                shading=state["shading"],
                lighting=lit,
                lights=len(lights) if lit else 0,
                specular_model=state["specular_model"],
                local_viewer=state["local_viewer"],
                two_sided=state["two_sided"],
                color_material=state["color_material"],
                vertex_colors=mesh.colors is not None,
                fog=state["fog_mode"],
                positional=lit and any(nodes[li].position[3] != 0.0 for li in lights),
                spots=lit and any(nodes[li].spot_cutoff != 180.0 for li in lights),
            )
            key = (mesh.id, mat, st, lights if lit else (), key_prog)
            g = groups.get(key)
            if g is None:
                g = groups[key] = DrawGroup(mesh, mat, st, lights if lit else (), key_prog)
            g.instances.append(i)
            g.colors.append(node.color)
            g.node_ids.append(node.id)
    ordered = sorted(groups.values(), key=lambda g: (repr(g.program), g.material, g.mesh.id))
    return RenderList(ordered, [li for li, _, _ in scopes], visited, dropped)
