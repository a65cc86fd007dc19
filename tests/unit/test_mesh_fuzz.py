"""Fuzz-style: ~100 corrupted meshes (truncated, bytes flipped, garbage with the right suffix)
generated from valid ones each load or raise ValueError through ``load_mesh``, in bounded time.

Each load runs in a worker thread with a deadline; a load still running after it counts as a hang.
``FUZZ_REPORT=1`` prints the numbers (files tried, loaded, refused, crashes, hangs)."""

import os
import random
import threading
import time

import pytest
import trimesh

from renderer.geometry.load import load_mesh
from renderer.geometry.mesh import MeshData

pytestmark = pytest.mark.timeout(600)

SECONDS_PER_FILE = 20


def _valid(tmp_path):
    """name -> bytes of valid meshes of every format (glTF with its .bin files beside it)."""
    m = trimesh.creation.icosphere(subdivisions=1)
    out = {}
    for suffix, kind, kw in ((".obj", "obj", {}), (".stl", "stl", {}), ("_a.stl", "stl_ascii", {}),
                             (".ply", "ply", {}), ("_a.ply", "ply", {"encoding": "ascii"}),
                             (".off", "off", {}), (".glb", "glb", {}), (".3mf", "3mf", {}),
                             (".dae", "dae", {})):
        data = m.export(file_type=kind, **kw)
        out["mesh" + suffix] = data if isinstance(data, bytes) else data.encode()
    for name, data in m.export(file_type="gltf").items():
        if name.endswith(".bin"):
            (tmp_path / name).write_bytes(data)  # shared by every corrupted glTF
        else:
            out["mesh.gltf"] = data
    return out


def _corrupt(rng, name, data):
    stem, dot, suffix = name.rpartition(".")
    yield f"trunc_half_{stem}.{suffix}", data[: len(data) // 2]
    yield f"trunc_rand_{stem}.{suffix}", data[: rng.randrange(1, max(2, len(data)))]
    for k in range(5):
        b = bytearray(data)
        for _ in range(rng.choice((1, 4, 32))):
            i = rng.randrange(len(b))
            b[i] = rng.randrange(256)
        yield f"flip{k}_{stem}.{suffix}", bytes(b)
    yield f"garbage_{stem}.{suffix}", rng.randbytes(rng.choice((0, 7, 300, 5000)))
    yield f"zeros_{stem}.{suffix}", bytes(rng.choice((1, 84, 4096)))
    yield f"tail_{stem}.{suffix}", data[len(data) // 3:]


def _load(path, box):
    try:
        box["result"] = load_mesh(path)
    except BaseException as exc:  # noqa: BLE001 - classified by the test
        box["error"] = exc


def test_corrupted_meshes_load_or_raise_value_error(tmp_path):
    rng = random.Random(8)
    tried = loaded = refused = 0
    crashes, hangs, slowest = [], [], 0.0
    for name, data in _valid(tmp_path).items():
        for fname, blob in _corrupt(rng, name, data):
            path = tmp_path / fname
            path.write_bytes(blob)
            box = {}
            t0 = time.monotonic()
            worker = threading.Thread(target=_load, args=(path, box), daemon=True)
            worker.start()
            worker.join(SECONDS_PER_FILE)
            slowest = max(slowest, time.monotonic() - t0)
            tried += 1
            if worker.is_alive():
                hangs.append(fname)
            elif "error" in box:
                if isinstance(box["error"], ValueError) and "\n" not in str(box["error"]):
                    refused += 1
                else:
                    crashes.append(f"{fname}: {type(box['error']).__name__}: {box['error']}")
            else:
                assert isinstance(box["result"], MeshData)
                loaded += 1
    if os.environ.get("FUZZ_REPORT"):
        print(f"\nfuzz: {tried} files, {loaded} loaded, {refused} refused, {len(crashes)} crashes, "
              f"{len(hangs)} hangs, slowest {slowest:.2f} s")
    assert tried >= 100
    assert not crashes, crashes
    assert not hangs, hangs
