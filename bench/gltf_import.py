"""How long importing a Sponza-sized glTF takes: 100 nodes, 50 materials, 1 M triangles.

``python -m bench.gltf_import [--runs N] [--format glb|gltf]`` builds the file with pygltflib
and numpy in a temporary folder and times ``renderer.interchange.gltf_read.read_gltf`` on it
(best and median of N runs, wall clock; and its two halves, ``decode_gltf``, which the app
runs on a worker thread, and ``build_gltf``):

* 100 nodes in a two-level hierarchy (10 groups of 10), each with its own mesh of 10,000
  triangles (a 50 x 100 grid with normals and texture coordinates, uint32 indices), so
  1,000,000 triangles and 515,100 vertices;
* 50 materials (each used by two meshes), 10 of them with a 512 x 512 PNG base colour texture
  embedded in the file.

Issue 12's target: under 3 s on this machine.
"""

from __future__ import annotations

import argparse
import io
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

TARGET = 3.0
NODES, MATERIALS, TEXTURES = 100, 50, 10
QX, QY = 50, 100  # quads per mesh: 2 * 50 * 100 = 10,000 triangles


def _grid():
    xs, ys = np.meshgrid(np.linspace(0, 1, QX + 1), np.linspace(0, 1, QY + 1))
    pos = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(np.float32)
    nrm = np.tile(np.array([0, 0, 1], np.float32), (len(pos), 1))
    uv = np.column_stack([xs.ravel(), 1 - ys.ravel()]).astype(np.float32)
    i = np.arange(QY)[:, None] * (QX + 1) + np.arange(QX)[None, :]
    a, b, c, d = i, i + 1, i + QX + 2, i + QX + 1
    tris = np.stack([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], -2).reshape(-1).astype(np.uint32)
    return pos, nrm, uv, tris


def _png(seed: int) -> bytes:
    from PIL import Image

    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (512, 512, 3), dtype=np.uint8)
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG", compress_level=1)
    return buf.getvalue()


def build(path: Path) -> dict:
    """Write the benchmark scene to ``path`` (.glb or .gltf + .bin); its numbers."""
    import pygltflib as g

    pos, nrm, uv, tris = _grid()
    blob = bytearray()
    gltf = g.GLTF2(asset=g.Asset(version="2.0", generator="bench.gltf_import"))

    def view(data: bytes, target=None) -> int:
        while len(blob) % 4:
            blob.append(0)
        gltf.bufferViews.append(g.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data),
                                             target=target))
        blob.extend(data)
        return len(gltf.bufferViews) - 1

    def accessor(a: np.ndarray, ctype: int, kind: str, target=None, minmax=False) -> int:
        acc = g.Accessor(bufferView=view(a.tobytes(), target), componentType=ctype,
                         count=len(a) if a.ndim > 1 else a.size, type=kind)
        if minmax:
            acc.min, acc.max = a.min(0).tolist(), a.max(0).tolist()
        gltf.accessors.append(acc)
        return len(gltf.accessors) - 1

    for t in range(TEXTURES):
        gltf.images.append(g.Image(bufferView=view(_png(t)), mimeType="image/png"))
        gltf.textures.append(g.Texture(source=t, sampler=0))
    gltf.samplers.append(g.Sampler(magFilter=9729, minFilter=9987))
    rng = np.random.default_rng(0)
    for m in range(MATERIALS):
        pbr = g.PbrMetallicRoughness(baseColorFactor=[*rng.random(3).tolist(), 1.0],
                                     metallicFactor=float(rng.random()),
                                     roughnessFactor=float(rng.random()))
        if m < TEXTURES:
            pbr.baseColorTexture = g.TextureInfo(index=m)
        gltf.materials.append(g.Material(name=f"material {m}", pbrMetallicRoughness=pbr))
    for n in range(NODES):
        shift = np.array([n % 10, n // 10, 0], np.float32) * 1.1
        p = accessor(pos + shift, 5126, "VEC3", 34962, minmax=True)
        attrs = g.Attributes(POSITION=p, NORMAL=accessor(nrm, 5126, "VEC3", 34962),
                             TEXCOORD_0=accessor(uv, 5126, "VEC2", 34962))
        prim = g.Primitive(attributes=attrs, indices=accessor(tris, 5125, "SCALAR", 34963),
                           material=n % MATERIALS)
        gltf.meshes.append(g.Mesh(name=f"mesh {n}", primitives=[prim]))
        gltf.nodes.append(g.Node(name=f"part {n}", mesh=n))
    groups = []
    for k in range(NODES // 10):
        gltf.nodes.append(g.Node(name=f"group {k}", children=list(range(10 * k, 10 * k + 10)),
                                 translation=[0.0, 0.0, -float(k)]))
        groups.append(len(gltf.nodes) - 1)
    gltf.scenes = [g.Scene(nodes=groups)]
    gltf.scene = 0
    if path.suffix == ".glb":
        gltf.buffers = [g.Buffer(byteLength=len(blob))]
        gltf.set_binary_blob(bytes(blob))
        gltf.save_binary(str(path))
    else:
        (path.parent / "bench.bin").write_bytes(bytes(blob))
        gltf.buffers = [g.Buffer(byteLength=len(blob), uri="bench.bin")]
        gltf.save_json(str(path))
    return {"nodes": len(gltf.nodes), "meshes": NODES, "materials": MATERIALS,
            "triangles": NODES * len(tris) // 3, "bytes": len(blob)}


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--format", choices=("glb", "gltf"), default="glb")
    args = ap.parse_args(argv)

    from renderer.interchange.gltf_read import build_gltf, decode_gltf, read_gltf

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"bench.{args.format}"
        t0 = time.perf_counter()
        info = build(path)
        built = time.perf_counter() - t0
        print(f"glTF import: {info['nodes']} nodes ({NODES} with meshes), {info['materials']} "
              f"materials, {TEXTURES} textures, {info['triangles']:,} triangles; "
              f"{path.stat().st_size / 2**20:.1f} MB {args.format} (built in {built:.1f} s)")
        times, halves = [], []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            decoded = decode_gltf(path)
            t1 = time.perf_counter()
            result = build_gltf(decoded)
            t2 = time.perf_counter()
            times.append(t2 - t0)
            halves.append((t1 - t0, t2 - t1))
            del result, decoded
        s = read_gltf(path).summary
    assert s.triangles == info["triangles"] and s.materials == MATERIALS, s
    best, median = min(times), statistics.median(times)
    print(f"  read_gltf: best {best:.2f} s, median {median:.2f} s of {args.runs} "
          f"(target < {TARGET:g} s: {'met' if median < TARGET else 'NOT met'})")
    dec, bld = (statistics.median(h[k] for h in halves) for k in (0, 1))
    print(f"  of which decode_gltf (worker thread) {dec:.2f} s, build_gltf (nodes) {bld:.2f} s")
    print(f"  summary: {s.line()}")
    return median


if __name__ == "__main__":
    main()
