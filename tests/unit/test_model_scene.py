"""A model file as a document (``frustum FILE``, ``frustum render FILE``): the import under a new
root, its first camera active or else a framing camera, and a head-light when the file has no
lights; ``frustum render`` draws it."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from app.model_scene import model_scene
from renderer.scene import Camera, Light

ROOT = Path(__file__).resolve().parents[2]
QUADS = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\nv 2 1 0\n"
         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n")


def _pair(folder):
    Image.new("RGB", (4, 4), (40, 220, 40)).save(folder / "leaf.png")
    (folder / "pair.mtl").write_text("newmtl Red\nKd 0.9 0.1 0.1\nnewmtl Leaf\nKd 1 1 1\nmap_Kd leaf.png\n")
    (folder / "pair.obj").write_text("mtllib pair.mtl\n" + QUADS + "o Brick\nusemtl Red\nf 1 2 3 4\n"
                                     "o Leafy\nusemtl Leaf\nf 5/1 6/2 7/3 8/4\n")
    return folder / "pair.obj"


def _corners(box):
    lo, hi = box
    return [(x, y, z, 1.0) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def test_an_obj_gets_a_framing_camera_and_a_head_light(tmp_path):
    scene = model_scene(_pair(tmp_path))
    cam = scene.active_camera
    assert isinstance(cam, Camera) and cam.parents == (scene.root,)
    (light,) = cam.children
    assert isinstance(light, Light) and light.position == (0.0, 0.0, 1.0, 0.0)
    assert [n.name for n in scene.root.children] == ["pair", "Camera"]
    view = np.linalg.inv(scene.world_matrix(cam))
    for aspect in (0.6, 1.0, 4 / 3, 16 / 9):  # (a narrow viewport beside the docks, a render)
        m = cam.projection_matrix(aspect) @ view
        for c in _corners(scene.bounds()):
            clip = m @ np.array(c)
            assert np.all(np.abs(clip[:3] / clip[3]) < 1.0)


def test_frustum_render_an_obj_with_two_objects(tmp_path):
    png = tmp_path / "pair.png"
    out = subprocess.run([sys.executable, "-m", "app.cli", "render", str(_pair(tmp_path)), "-o",
                          str(png), "--size", "160x120"], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    red = (img[..., 0] > 120) & (img[..., 1] < 60) & (img[..., 2] < 60)
    green = (img[..., 1] > 120) & (img[..., 0] < 90) & (img[..., 2] < 90)
    assert red.mean() > 0.005 and green.mean() > 0.005  # the Red brick and the textured leaf
    # the brick is left of the leaf, as in the file (x 0..1 and 2..3, seen from the +z side)
    assert np.nonzero(red)[1].mean() < np.nonzero(green)[1].mean()


def test_a_gltf_camera_is_the_active_one_and_its_lights_are_kept(tmp_path):
    pytest.importorskip("renderer.interchange.gltf_read")
    import base64
    import struct

    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    uri = "data:application/octet-stream;base64," + base64.b64encode(pos).decode()
    gltf = {
        "asset": {"version": "2.0"}, "scene": 0,
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"name": "Tri", "mesh": 0}, {"name": "Eye", "camera": 0, "translation": [0, 0, 5]},
                  {"name": "Sun", "extensions": {"KHR_lights_punctual": {"light": 0}}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"byteLength": 36, "uri": uri}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50}}],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional"}]}},
    }
    (tmp_path / "cam.gltf").write_text(json.dumps(gltf))
    scene = model_scene(tmp_path / "cam.gltf")
    cam = scene.active_camera
    assert isinstance(cam, Camera) and cam.name != "Camera" or cam.parents[0] is not scene.root
    assert not any(isinstance(c, Light) and c.name == "Head-light" for c in cam.children)
    assert any(isinstance(n, Light) for n in scene.nodes)
