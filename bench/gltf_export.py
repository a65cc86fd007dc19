"""Benchmark: export S1 to glTF (``python -m bench.gltf_export``).

Issue 12's target: S1 (10,000 cubes on a 100 x 100 grid, each with its own transform) written
as a .glb in under 2 s and under 2 MB, the cube mesh written once.  The scene is S1's layout
(``bench.scenes``: the same matrices) with one cube ``Geometry`` shared by the 10,000
transforms, as a scene graph shares one mesh, under the benchmark's light, material and render
state.  Also printed, for comparison: S1 as ``bench.frustum_scene`` builds it for the render
benchmarks (a Geometry of its own per cube, each with its own colour: 10,000 glTF materials).
Times are the best of three runs, including building the document and writing the file.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

from bench.scenes import LIGHT_DIR, BenchScene
from renderer.scene import Geometry, Group, Light, Material, RenderState, Scene, Transform

TIME_LIMIT_S = 2.0
SIZE_LIMIT = 2 * 1024 * 1024


def shared_s1() -> Scene:
    """S1's 10,000 transforms over one shared cube geometry."""
    bs = BenchScene("S1")
    root = Group("Root")
    root.add_child(Light("sun", position=(*LIGHT_DIR, 0.0), ambient=(0.0, 0.0, 0.0, 1.0),
                         specular=(0.25, 0.25, 0.25, 1.0)))
    mat = root.add_child(Material("bench", ambient=(0.85, 0.85, 0.85, 1), diffuse=(0.85, 0.85, 0.85, 1),
                                  specular=(1, 1, 1, 1), shininess=32))
    state = mat.add_child(RenderState("bench", shading="phong", cull="back"))
    cube = Geometry("cube", "cube")
    mats = bs.matrices_at(0)
    for i in range(bs.n):
        state.add_child(Transform(mats[i], name=f"cube {i}")).add_child(cube)
    return Scene(root)


def measure(scene, path: str, runs: int = 3) -> tuple[float, int]:
    from renderer.interchange.gltf_write import write_gltf

    best = float("inf")
    for _ in range(runs):
        t0 = time.perf_counter()
        write_gltf(scene, path)
        best = min(best, time.perf_counter() - t0)
    return best, os.path.getsize(path)


def _glb_json(path: str) -> dict:
    import json
    import struct

    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack_from("<I", data, 12)
    return json.loads(data[20:20 + n])


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "s1.glb")
        seconds, size = measure(shared_s1(), path)
        doc = _glb_json(path)
        ok = seconds < TIME_LIMIT_S and size < SIZE_LIMIT and len(doc["meshes"]) == 1
        print(f"S1 shared cube -> .glb: {seconds:.2f} s (target < {TIME_LIMIT_S:g} s), "
              f"{size / 1e6:.2f} MB = {size:,} bytes (target < 2 MB = {SIZE_LIMIT:,}), "
              f"{len(doc['nodes']):,} glTF nodes, {len(doc['meshes'])} mesh: {'ok' if ok else 'MISSED'}")
        from bench.frustum_scene import build

        scene, _ = build(BenchScene("S1"), LIGHT_DIR)
        s2, z2 = measure(scene, path, runs=1)
        doc = _glb_json(path)
        print(f"S1 as bench.frustum_scene builds it (a geometry and colour per cube) -> .glb: "
              f"{s2:.2f} s, {z2 / 1e6:.2f} MB, {len(doc['meshes']):,} meshes, "
              f"{len(doc['materials']):,} materials (for comparison; no target)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
