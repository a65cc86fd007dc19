"""Stand-ins for the lead's interchange modules (result, pbr, punctual, cameras, texmatrix)
with the signatures of the issue-12 design, used only until those modules are merged.

``gltf_lead`` imports the real ones when they exist and these otherwise; this file is deleted
once they are on the branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..scene.node import Group
from ..scene.state import Light, Material
from ..scene.transform import Camera


class ImportCancelled(Exception):
    """The user cancelled an import."""


@dataclass
class ImportSummary:
    nodes: int = 0
    meshes: int = 0
    triangles: int = 0
    materials: int = 0
    textures: int = 0
    lights: int = 0
    cameras: int = 0
    approximated: tuple = ()

    def line(self) -> str:
        return (f"{self.nodes} nodes, {self.meshes} meshes, {self.triangles:,} triangles, "
                f"{self.materials} materials, {self.textures} textures")

    def lines(self) -> list[str]:
        return [self.line(), *self.approximated]


class ImportedScene(NamedTuple):
    root: Group
    cameras: list
    lights: list
    summary: ImportSummary
    warnings: tuple = ()


def material_from_gltf(mat: dict, name) -> Material:
    pbr = mat.get("pbrMetallicRoughness") or {}
    base = tuple(float(c) for c in pbr.get("baseColorFactor", (1, 1, 1, 1)))
    metal = float(pbr.get("metallicFactor", 1.0))
    rough = float(pbr.get("roughnessFactor", 1.0))
    e = tuple(float(c) for c in mat.get("emissiveFactor", (0, 0, 0)))
    spec = tuple(min(1.0, (0.04 * (1 - metal) + b * metal) * (1 - rough) + 0.04) for b in base[:3])
    return Material(name, ambient=(*(0.2 * b for b in base[:3]), base[3]), diffuse=base,
                    specular=(*spec, 1.0), emission=(*e, 1.0),
                    shininess=max(0.0, min(128.0, 2.0 / max(rough, 0.01) ** 4 - 2.0)))


def light_from_gltf(light: dict, world, name) -> Light:
    m = np.eye(4) if world is None else np.asarray(world, float)
    pos = m @ np.array([0.0, 0.0, 0.0, 1.0])
    d = m[:3, :3] @ np.array([0.0, 0.0, -1.0])
    d = d / (np.linalg.norm(d) or 1.0)
    colour = [float(c) * float(light.get("intensity", 1.0)) for c in light.get("color", (1, 1, 1))]
    kw = dict(diffuse=(*colour, 1.0), specular=(*colour, 1.0))
    kind = light.get("type")
    if kind == "directional":
        return Light(name, position=(*(-d).tolist(), 0.0), **kw)
    rng = light.get("range")
    q = 1.0 if rng is None else 1.0 / float(rng) ** 2
    kw.update(position=tuple(pos[:3].tolist()) + (1.0,), constant_attenuation=1.0,
              quadratic_attenuation=q)
    if kind == "spot":
        spot = light.get("spot") or {}
        outer = math.degrees(float(spot.get("outerConeAngle", math.pi / 4)))
        kw.update(spot_direction=tuple(d.tolist()), spot_cutoff=min(outer, 90.0), spot_exponent=2.0)
    return Light(name, **kw)


def camera_from_gltf(cam: dict, name) -> Camera:
    if cam.get("type") == "orthographic":
        o = cam.get("orthographic") or {}
        x, y = float(o.get("xmag", 1)), float(o.get("ymag", 1))
        c = Camera(name, projection="orthographic", left=-x, right=x, bottom=-y, top=y,
                   near=float(o.get("znear", 0.01)), far=float(o.get("zfar", 100)))
    else:
        p = cam.get("perspective") or {}
        near = float(p.get("znear", 0.01))
        c = Camera(name, projection="perspective", fovy=math.degrees(float(p.get("yfov", 0.8))),
                   aspect=p.get("aspectRatio"), near=near, far=float(p.get("zfar") or near * 1e4))
    c.pose = np.eye(4)
    return c


def texture_transform_from_gltf(ext: dict) -> np.ndarray:
    ox, oy = (float(v) for v in ext.get("offset", (0.0, 0.0)))
    r = float(ext.get("rotation", 0.0))
    sx, sy = (float(v) for v in ext.get("scale", (1.0, 1.0)))
    c, s = math.cos(r), math.sin(r)
    m3 = np.array([[1, 0, ox], [0, 1, oy], [0, 0, 1.0]]) @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1.0]]) \
        @ np.diag([sx, sy, 1.0])
    flip = np.array([[1, 0, 0], [0, -1, 1], [0, 0, 1.0]])
    g = flip @ m3 @ flip
    out = np.eye(4)
    out[:2, :2] = g[:2, :2]
    out[:2, 3] = g[:2, 2]
    return out
