"""Issue 10: every format the import dialog offers (``MESH_SUFFIXES``) loads, with the project's
declared dependencies, plus a Latin-1 OBJ; the dependencies trimesh needs are in pyproject."""

import tomllib
from pathlib import Path

import pytest
import trimesh

from renderer.geometry.load import MESH_SUFFIXES, load_mesh

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.timeout(120)


def _write(tmp_path, suffix):
    """A box (12 triangles) as a file of ``suffix``, written by trimesh's exporters."""
    box = trimesh.creation.box()
    if suffix == ".gltf":
        for name, data in box.export(file_type="gltf").items():
            (tmp_path / name).write_bytes(data)
        return tmp_path / "model.gltf"
    kind = {".ply_ascii": "ply"}.get(suffix, suffix[1:])
    kw = {"encoding": "ascii"} if suffix == ".ply_ascii" else {}
    data = box.export(file_type=kind, **kw)
    path = tmp_path / f"box{'.ply' if suffix == '.ply_ascii' else suffix}"
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return path


@pytest.mark.parametrize("suffix", [*MESH_SUFFIXES, ".ply_ascii"])
def test_every_offered_format_loads(tmp_path, suffix):
    path = _write(tmp_path, suffix)
    if suffix == ".ply_ascii":
        assert b"format ascii" in path.read_bytes()[:100]
    mesh = load_mesh(path)
    assert mesh.triangle_count == 12 and mesh.vertex_count >= 8


def test_the_offered_suffixes_are_suffixes_files_have():
    """Not trimesh's internal type names ("stl_ascii" is its exporter's, an ASCII STL is .stl)."""
    import re

    assert ".stl_ascii" not in MESH_SUFFIXES and ".stl" in MESH_SUFFIXES
    assert all(re.fullmatch(r"\.[a-z0-9]+", s) for s in MESH_SUFFIXES), MESH_SUFFIXES


def test_stl_ascii_file_named_stl_loads(tmp_path):
    path = tmp_path / "a.stl"
    path.write_text(trimesh.creation.box().export(file_type="stl_ascii"))
    assert path.read_bytes().startswith(b"solid")
    assert load_mesh(path).triangle_count == 12


def test_latin1_obj_off_and_ascii_ply_load(tmp_path):
    obj = tmp_path / "caf\u00e9.obj"
    obj.write_bytes("# mod\u00e8le \u00e9t\u00e9 \u00e0 Z\u00fcrich\no t\u00eate\n"
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode("latin-1"))
    assert load_mesh(obj).triangle_count == 1
    off = tmp_path / "m.off"
    off.write_bytes("OFF\n# \u00e9t\u00e9\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".encode("latin-1"))
    assert load_mesh(off).triangle_count == 1
    ply = tmp_path / "m.ply"
    ply.write_bytes("ply\nformat ascii 1.0\ncomment \u00e9t\u00e9 \u00e0 Z\u00fcrich\n"
                    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".encode("latin-1"))
    assert load_mesh(ply).triangle_count == 1
    binary = trimesh.creation.box().export(file_type="ply")  # binary body, Latin-1 comment
    ply.write_bytes(binary.replace(b"ply\n", "ply\ncomment \u00e9t\u00e9\n".encode("latin-1"), 1))
    assert load_mesh(ply).triangle_count == 12


def test_pyproject_declares_what_trimesh_needs_for_these_formats():
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    names = {d.split(">")[0].split("=")[0].split("<")[0].strip().lower() for d in deps}
    for need in ("trimesh", "networkx", "lxml", "pycollada", "charset-normalizer", "scipy", "pillow"):
        assert need in names, f"pyproject.toml does not depend on {need}"
