"""A benchmark scene as a Frustum scene graph: one directional light, Phong shading, culling.

S1/S3: a Transform per cube (each with its own matrix) over one shared cube Geometry whose
``color`` drives ambient and diffuse (``color_material``, like GL_COLOR_MATERIAL).  S3 moves
all 1,000 transforms each frame through one ``TransformBatch``.  S2: one Geometry holding the
imported mesh.
"""

from __future__ import annotations

from renderer.geometry import MeshData
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Transform


def build(bs, light_dir):
    root = Group("Root")
    root.add_child(Light("sun", position=(*light_dir, 0.0), ambient=(0.0, 0.0, 0.0, 1.0),
                         specular=(0.25, 0.25, 0.25, 1.0)))
    mat = root.add_child(Material("bench", ambient=(0.15, 0.15, 0.15, 1), diffuse=(0.85, 0.85, 0.85, 1),
                                  specular=(1, 1, 1, 1), shininess=32))
    state = mat.add_child(RenderState("bench", shading="phong", cull="back",
                                      color_material=bs.key != "S2", global_ambient=(0.15, 0.15, 0.15, 1)))
    transforms = []
    if bs.key == "S2":
        mesh = MeshData(bs.vertices, bs.faces, normals=bs.normals, name="icosphere(8)")
        state.add_child(Geometry(mesh=mesh, name="icosphere", color=(0.8, 0.55, 0.3, 1.0)))
    else:
        mats = bs.matrices_at(0)
        for i in range(bs.n):
            t = state.add_child(Transform(mats[i], name=f"cube {i}"))
            t.add_child(Geometry("cube", "cube", color=tuple(bs.colors[i])))
            transforms.append(t)
    scene = Scene(root)
    scene.settings.clear_color = (0.1, 0.1, 0.12, 1.0)
    return scene, transforms
