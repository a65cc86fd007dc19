"""An imported glTF drawn by the renderer (offscreen, pixels read back), through its own camera
and its own light: a red base-colour quad draws red, a textured quad shows its texels the right
way up, a blended pane lets what is behind it through, a single-sided quad seen from behind is
culled and a mirrored one facing the camera is not."""

import math
import os

import numpy as np
import pygltflib
import pytest
from gltf_assets import GltfBuilder, png_bytes

from renderer.interchange.gltf_read import read_gltf
from renderer.scene import Scene
from renderer.view import scene_camera_matrices

RED, GREEN, BLUE, WHITE = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)


def _quad(b, x0, y0, size, z=0.0, *, material=None, uv=False, back=False):
    """A square in the plane z facing +z (or -z with ``back``), lower-left corner (x0, y0)."""
    p = np.array([[x0, y0, z], [x0 + size, y0, z], [x0 + size, y0 + size, z], [x0, y0 + size, z]],
                 np.float32)
    n = np.tile(np.array([0, 0, -1 if back else 1], np.float32), (4, 1))
    attrs = {"NORMAL": b.accessor(n)}
    if uv:  # glTF's uv: (0, 0) is the image's top-left corner
        attrs["TEXCOORD_0"] = b.accessor(np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32))
    tris = [0, 2, 1, 0, 3, 2] if back else [0, 1, 2, 0, 2, 3]
    return b.mesh(p, tris, material=material, **attrs)


def _material(b, rgba, **kw):
    b.gltf.materials.append(pygltflib.Material(pbrMetallicRoughness=pygltflib.PbrMetallicRoughness(
        baseColorFactor=list(rgba), metallicFactor=0.0, roughnessFactor=1.0, **kw.pop("pbr", {})), **kw))
    return len(b.gltf.materials) - 1


@pytest.fixture()
def imported(tmp_path):
    b = GltfBuilder()
    red = _material(b, (1, 0, 0, 1))
    b.image(png_bytes([[RED, GREEN], [BLUE, WHITE]]))  # top row first
    b.gltf.samplers.append(pygltflib.Sampler(magFilter=9728, minFilter=9728))
    b.gltf.textures.append(pygltflib.Texture(source=0, sampler=0))
    tiles = _material(b, (1, 1, 1, 1), pbr={"baseColorTexture": pygltflib.TextureInfo(index=0)})
    glass = _material(b, (0, 0, 1, 0.5), alphaMode="BLEND")
    nodes = [
        b.node(name="red", mesh=_quad(b, -2.2, 0.2, 2.0, material=red)),
        b.node(name="tiles", mesh=_quad(b, 0.2, 0.2, 2.0, material=tiles, uv=True)),
        b.node(name="behind", mesh=_quad(b, -2.2, -2.2, 2.0, material=red)),
        b.node(name="glass", mesh=_quad(b, -2.2, -2.2, 2.0, z=0.5, material=glass)),
        b.node(name="backwards", mesh=_quad(b, 0.2, -2.2, 2.0, material=red, back=True)),
        # mirrored in x: glTF's front face is then the clockwise one, and it faces the camera
        b.node(name="mirror", mesh=_quad(b, -1.2, 2.35, 0.5, material=red), scale=[-1, 1, 1]),
    ]
    b.gltf.cameras.append(pygltflib.Camera(type="perspective", perspective=pygltflib.Perspective(
        yfov=math.radians(60), aspectRatio=1.0, znear=0.5, zfar=50)))
    b.gltf.extensions = {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": 1.0}]}}
    b.gltf.extensionsUsed = ["KHR_lights_punctual"]
    sun = b.node(name="sun", extensions={"KHR_lights_punctual": {"light": 0}})  # shines along -z
    cam = b.node(name="eye", camera=0, translation=[0, 0, 5])
    b.scene(*nodes, sun, cam)
    return read_gltf(b.save(tmp_path / "look.glb"))


def _pixel(image, view, proj, point):
    """The pixel of ``image`` (top row first) where the world ``point`` lands."""
    clip = proj @ view @ np.array([*point, 1.0])
    x, y = clip[:2] / clip[3]
    h, w = image.shape[:2]
    col = int((x + 1) / 2 * w)
    row = int((1 - (y + 1) / 2) * h)
    return tuple(int(c) for c in image[row, col])


def test_the_imported_scene_draws_through_its_own_camera_and_light(imported, draw):
    scene = Scene(imported.root)
    scene.active_camera = imported.cameras[0]
    view, proj = scene_camera_matrices(scene, 1.0)
    img = draw(scene, view, proj)
    if os.environ.get("FRUSTUM_SHOTS"):
        from PIL import Image

        shots = os.environ["FRUSTUM_SHOTS"]
        Image.fromarray(img.astype(np.uint8)).save(os.path.join(shots, "gltf_import.png"))

    def at(x, y, z=0.0):
        return _pixel(img, view, proj, (x, y, z))

    # lit by the directional light head on (N.L = 1) plus the global ambient: pure red
    assert at(-1.2, 1.2) == RED
    # the texture's top-left texel is at the quad's top-left corner (glTF's uv origin)
    assert at(0.7, 1.7) == RED and at(1.7, 1.7) == GREEN
    assert at(0.7, 0.7) == BLUE and at(1.7, 0.7) == WHITE
    # half-transparent blue over red: src alpha blending, 0.5 each
    r, g, bl = at(-1.2, -1.2, 0.5)
    assert abs(r - 128) <= 2 and g == 0 and abs(bl - 128) <= 2, (r, g, bl)
    # the single-sided quad faces away from the camera: culled, the black background shows
    assert at(1.2, -1.2) == (0, 0, 0)
    # the mirrored quad (x from 0.7 to 1.2) is drawn, its front face towards the camera
    assert at(0.95, 2.6) == RED and at(-0.95, 2.6) == (0, 0, 0)
    # and the background between the quads is the clear colour
    assert at(0.0, 0.0) == (0, 0, 0)
