"""The course's texture-mapping examples (section 3.2): Example 7, figures 3.3-3.5, a textured model.

Each builder returns a ``Scene`` like ``renderer.examples``' builders (registered there in
``EXAMPLES``).  The course's own images are not available, so the examples use Frustum's
built-in images; ``_image`` picks the one that shows the point best when this build has it
(``uv_grid``, ``fine_checker``) and the checkerboard otherwise.

The course's ``Primitive::drawSphere`` enables ``GL_TEXTURE_GEN_S/T`` inside the sphere's
drawing only, so the sphere of Example 7 has its own texture state (a ``Texture`` node over
the sphere, which beats the one in scope, as the last ``glTexGen`` would); the cube keeps the
per-vertex texture coordinates of its faces.
"""

from __future__ import annotations

import math

import numpy as np

from . import imaging
from . import math as fm
from .geometry import MeshData
from .scene import Camera, Geometry, Group, Light, Material, Scene, Texture, Transform
from .scene.texture import TEXGEN_PRESETS

__all__ = ["example_7", "example_texgen_a", "example_texgen_b", "example_texgen_c",
           "example_eye_linear", "example_sphere_map", "example_mipmap", "example_textured_model",
           "vase_mesh"]

THETA = 30.0  # as in renderer.examples: the course's animated angle, frozen


def _image(preferred: str) -> str:
    name = preferred if preferred in imaging.BUILTIN_IMAGES else "checkerboard"
    return "builtin:" + name


def _course_texture(name="glBindTexture(GL_TEXTURE_2D, texture)", **kw) -> Texture:
    """The course's listing: GL_REPEAT in s and t, GL_LINEAR for both filters, GL_MODULATE."""
    kw.setdefault("image", _image("checkerboard"))
    return Texture(name, wrap_s="repeat", wrap_t="repeat", mag_filter="linear",
                   min_filter="linear", env_mode="modulate", **kw)


def _lit_scene(eye=(0.0, 0.0, 5.0)) -> tuple[Scene, Group]:
    root = Group("Root")
    scene = Scene(root)
    scene.settings.clear_color = (0.0, 0.0, 0.0, 1.0)
    cam = root.add_child(Camera("Camera", fovy=60, near=0.1, far=100, eye=eye))
    scene.active_camera = cam
    root.add_child(Light("GL_LIGHT0", position=(-1.0, 1.0, 2.0, 0.0)))
    return scene, root.add_child(Material("white", diffuse=(0.9, 0.9, 0.9, 1.0),
                                          ambient=(0.3, 0.3, 0.3, 1.0)))


def _sphere(name="drawSphere()") -> Geometry:
    return Geometry("course_sphere", name, params={"radius": 1.0, "step": 10.0})


def example_7() -> Scene:
    """Example 7 (figure 3.2): a cube textured by per-vertex coordinates and a sphere textured
    by object-linear generation, s plane (0.25, 0, 0, 0) and t plane (0, 0.5, 0, 0)."""
    scene, lit = _lit_scene(eye=(0.0, 0.0, 9.0))  # both shapes even in a narrow viewport
    tex = lit.add_child(_course_texture())
    left = tex.add_child(Transform(translation=(-1.5, 0, 0), name="glTranslatef(-1.5, 0, 0)"))
    left.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)")).add_child(
        Geometry("cube", "drawCube() with glTexCoord2f", params={"size": 1.6}))
    right = tex.add_child(Transform(translation=(1.5, 0, 0), name="glTranslatef(1.5, 0, 0)"))
    right = right.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)"))
    s_plane, t_plane = TEXGEN_PRESETS["Example 7"]
    gen = right.add_child(_course_texture(
        "glTexGen GL_OBJECT_LINEAR (in drawSphere)", texgen_s="object_linear",
        texgen_t="object_linear", object_plane_s=s_plane, object_plane_t=t_plane))
    gen.add_child(_sphere())
    return scene


def _texgen_sphere(mode: str, planes: tuple, label: str) -> Scene:
    """The sphere of Example 7 alone, with texture generation ``mode`` and the (s, t) planes.
    The texture sits above the rotation: object-linear coordinates turn with the sphere,
    eye-linear ones stay with the viewer."""
    scene, lit = _lit_scene(eye=(0.0, 0.0, 3.5))
    s_plane, t_plane = planes
    kw = dict(texgen_s=mode, texgen_t=mode)
    if mode == "object_linear":
        kw.update(object_plane_s=s_plane, object_plane_t=t_plane)
    elif mode == "eye_linear":
        kw.update(eye_plane_s=s_plane, eye_plane_t=t_plane)
    tex = lit.add_child(_course_texture(label, **kw))
    spin = tex.add_child(Transform(fm.rotate(THETA, 1, 1, 0), name="glRotatef(theta, 1, 1, 0)"))
    spin.add_child(_sphere())
    return scene


def example_texgen_a() -> Scene:
    """Figure 3.3 (a): object linear, s = (0.25, 0, 0, 0), t = (0, 0.25, 0, 0)."""
    return _texgen_sphere("object_linear", TEXGEN_PRESETS["Figure 3.3 (a)"],
                          "GL_OBJECT_LINEAR s = (0.25, 0, 0, 0) t = (0, 0.25, 0, 0)")


def example_texgen_b() -> Scene:
    """Figure 3.3 (b): object linear, s = (0.125, 0, 0, 0), t = (0, 0.125, 0, 0)."""
    return _texgen_sphere("object_linear", TEXGEN_PRESETS["Figure 3.3 (b)"],
                          "GL_OBJECT_LINEAR s = (0.125, 0, 0, 0) t = (0, 0.125, 0, 0)")


def example_texgen_c() -> Scene:
    """Figure 3.3 (c): object linear, s = (0.125, 0.125, 0, 0), t = (0, 0.125, 0.125, 0)."""
    return _texgen_sphere("object_linear", TEXGEN_PRESETS["Figure 3.3 (c)"],
                          "GL_OBJECT_LINEAR s = (0.125, 0.125, 0, 0) t = (0, 0.125, 0.125, 0)")


def example_eye_linear() -> Scene:
    """Figure 3.4 (a): figure 3.3 (b)'s planes with GL_EYE_LINEAR instead."""
    return _texgen_sphere("eye_linear", TEXGEN_PRESETS["Figure 3.3 (b)"],
                          "GL_EYE_LINEAR s = (0.125, 0, 0, 0) t = (0, 0.125, 0, 0)")


def example_sphere_map() -> Scene:
    """Figure 3.4 (b): GL_SPHERE_MAP (environment-map coordinates from the eye-space normal)."""
    return _texgen_sphere("sphere_map", TEXGEN_PRESETS["Figure 3.3 (b)"], "GL_SPHERE_MAP")


MIPMAP_REPEATS = 40.0  # checkerboard images along each receding plane (2 across it)
# the floor lies a little below the viewport's grid (y = 0, ``renderer.overlay``) so the two do
# not z-fight: 0.01 is far beyond the depth buffer's resolution where the grid is (within 15
# units of the camera), and too little for the floor to look raised off its grid
FLOOR_Y = -0.01


def example_mipmap() -> Scene:
    """Figure 3.5 (b) and (c): two receding checkerboard planes, the left minified with
    GL_LINEAR (no mipmaps: it shimmers and shows moire far away), the right with
    GL_LINEAR_MIPMAP_LINEAR (gluBuild2DMipmaps: it fades smoothly to grey)."""
    root = Group("Root")
    scene = Scene(root)
    scene.settings.set_fields(clear_color=(0.55, 0.65, 0.8, 1.0), lighting=False)
    cam = root.add_child(Camera("Camera", fovy=60, near=0.1, far=200, eye=(0.0, 1.2, 4.0),
                                center=(0.0, 0.0, -30.0)))
    scene.active_camera = cam
    image = _image("checkerboard")  # 8 x 8 squares: 16 across a plane, square tiles of 0.25
    for x, label, min_filter in ((-2.1, "(b) GL_LINEAR, no mipmaps", "linear"),
                                 (2.1, "(c) GL_LINEAR_MIPMAP_LINEAR", "linear_mipmap_linear")):
        t = root.add_child(Transform(translation=(x, FLOOR_Y, -38.0),
                                     name=f"glTranslatef({x:g}, {FLOOR_Y:g}, -38)"))
        tex = t.add_child(Texture(label, image=image, min_filter=min_filter, mag_filter="linear",
                                  wrap_s="repeat", wrap_t="repeat", mipmap_filter="box",
                                  scale=(MIPMAP_REPEATS / 20.0, MIPMAP_REPEATS)))  # (2, 40)
        tex.add_child(Geometry("plane", f"plane {label[:3]}",
                               params={"width": 4.0, "depth": 80.0, "divisions": 8}))
    return scene


def vase_mesh(slices: int = 48, stacks: int = 24) -> MeshData:
    """A vase (a surface of revolution) with per-vertex texture coordinates, as an imported
    model has them: s = 0..1 once around (the seam has its own vertices), t = 0..1 upwards."""
    t = np.linspace(0.0, 1.0, stacks + 1)
    s = np.linspace(0.0, 1.0, slices + 1)
    radius = 0.55 + 0.25 * np.sin(2.0 * math.pi * (t * 0.9 + 0.1)) + 0.15 * t
    height = 2.4 * t - 1.2
    T, S = np.meshgrid(t, s, indexing="ij")
    R = np.repeat(radius[:, None], slices + 1, axis=1)
    ang = 2.0 * math.pi * S
    pos = np.stack([R * np.cos(ang), np.repeat(height[:, None], slices + 1, axis=1),
                    -R * np.sin(ang)], -1).reshape(-1, 3)
    dr = np.gradient(radius, height)  # the outward normal of the profile (r(y), y)
    nprof = np.stack([np.ones_like(dr), -dr], -1) / np.sqrt(1.0 + dr ** 2)[:, None]
    NR = np.repeat(nprof[:, None, 0], slices + 1, axis=1)
    NY = np.repeat(nprof[:, None, 1], slices + 1, axis=1)
    nrm = np.stack([NR * np.cos(ang), NY, -NR * np.sin(ang)], -1).reshape(-1, 3)
    uvs = np.stack([S, T], -1).reshape(-1, 2)
    tris = []
    w = slices + 1
    for i in range(stacks):
        for j in range(slices):
            a, b, c, d = i * w + j, i * w + j + 1, (i + 1) * w + j + 1, (i + 1) * w + j
            tris += [(a, b, c), (a, c, d)]
    return MeshData(pos, np.array(tris), nrm, uvs, name="vase")


def example_textured_model() -> Scene:
    """A textured model: a mesh with per-vertex texture coordinates (glTexCoord2f per vertex,
    as an imported OBJ or glTF has them) and its own texture, the UV grid image."""
    scene, lit = _lit_scene(eye=(0.0, 0.6, 4.0))
    spin = lit.add_child(Transform(rotation=(0.0, THETA, 0.0), name="glRotatef(theta, 0, 1, 0)"))
    vase = spin.add_child(Geometry(mesh=vase_mesh(), name="vase (textured model)"))
    vase.texture = Texture("vase texture", image=_image("uv_grid"), min_filter="linear_mipmap_linear",
                           mag_filter="linear", anisotropy=4.0)
    return scene
