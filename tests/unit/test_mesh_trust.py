"""Issue 8 (mesh part), 9 and 12: what a scene may make Frustum build or read, and the messages.

Every refusal is a one-line ValueError naming the file (or parameter) and never blocks: the loads
that could hang on a FIFO run in a thread with a deadline, and a hang is unblocked and failed."""

import json
import os
import struct
import threading
import zipfile

import numpy as np
import pytest
import trimesh

from renderer.geometry import files, limits
from renderer.geometry.load import load_mesh
from renderer.geometry.mesh import MeshData
from renderer.geometry.primitives import build, validate_params

pytestmark = pytest.mark.timeout(60)

P3 = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]


def bounded(fn, *args, fifos=(), seconds=20):
    """``fn(*args)`` in a thread; if it is still running after ``seconds``, open the FIFOs for
    writing (which releases a reader blocked in open) and fail: the load hung."""
    box = {}

    def run():
        try:
            box["value"] = fn(*args)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            box["error"] = exc

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    if t.is_alive():
        for f in fifos:
            try:
                os.close(os.open(f, os.O_WRONLY | os.O_NONBLOCK))
            except OSError:
                pass
        t.join(5)
        pytest.fail(f"{fn.__name__}{args} hung for {seconds} s")
    if "error" in box:
        raise box["error"]
    return box["value"]


def imported_with_warning(path, **kw):
    """A mesh whose texture image is refused imports untextured, with one warning line."""
    model = imported(path, **kw)
    assert len(model.warnings) == 1
    return model.warnings[0]


def imported(path, **kw):
    """The mesh imports (never blocking on a FIFO it references), without a refused texture;
    any warning is one line."""
    from renderer.scene.model import load_model

    model = bounded(load_model, path, fifos=kw.pop("fifos", ()))
    assert model.texture is None and all("\n" not in w for w in model.warnings)
    return model


def refused(path, **kw):
    with pytest.raises(ValueError) as info:
        bounded(load_mesh, path, fifos=kw.pop("fifos", ()))
    msg = str(info.value)
    assert "\n" not in msg
    return msg


# 9: inline mesh data ----------------------------------------------------------------------------

@pytest.mark.parametrize("indices, words", [
    ([[0, 1, 2**32]], "4294967296 >= vertex count 3"),   # used to wrap to 0
    ([[0, 1, 1.9]], "1.9 is not a whole number"),        # used to become 1
    ([["0", "1", "2"]], "'0' is not a number"),           # used to pass
    ([[True, False, 2]], "True is not a number"),
    ([[-1, 0, 1]], "-1 is negative"),
    ([[0, 1, 2**70]], "out of range"),
    ([[0, 1, float("nan")]], "NaN"),
    ([[0, 1, 2], [0, 1]], "not a number"),
    (np.array([[True, False, True]]), "booleans"),
    (np.array([[0, 1, 2.5]]), "2.5 is not a whole number"),
])
def test_bad_indices_are_refused(indices, words):
    with pytest.raises(ValueError, match="mesh indices") as info:
        MeshData(P3, indices)
    assert words in str(info.value)


def test_whole_number_floats_and_wide_ints_are_accepted():
    assert MeshData(P3, [[0, 1, 2.0]]).indices.tolist() == [[0, 1, 2]]
    m = MeshData(P3, np.array([[0, 1, 2]], np.uint64), edges=np.array([[0, 1]], np.int64))
    assert m.indices.dtype == np.uint32 and m.edges.tolist() == [[0, 1]]


@pytest.mark.parametrize("edges, words", [([[0, 5]], "5 >= vertex count 3"), ([["0", 1]], "'0'"),
                                          ([[0, -1]], "negative"), ([[0, 0.5]], "whole number")])
def test_edges_are_range_checked(edges, words):
    with pytest.raises(ValueError, match="mesh edges") as info:
        MeshData(P3, [[0, 1, 2]], edges=edges)
    assert words in str(info.value)


@pytest.mark.parametrize("field, value", [("normals", [["0", 0, 1]] * 3), ("uvs", [[0, True]] * 3),
                                          ("colors", [[1, "x", 0]] * 3), ("positions", None)])
def test_vertex_arrays_must_be_numbers(field, value):
    if field == "positions":
        with pytest.raises(ValueError, match="mesh positions: '1' is not a number"):
            MeshData([["1", "2", "3"]], [])
        return
    with pytest.raises(ValueError, match=f"mesh {field}"):
        MeshData(P3, [[0, 1, 2]], **{field: value})


# 8: primitive limits ------------------------------------------------------------------------------

def test_sphere_4096_is_refused_before_building():
    with pytest.raises(ValueError) as info:
        validate_params("sphere", {"slices": 4096, "stacks": 4096})
    msg = str(info.value)
    assert "slices=4096" in msg and "stacks=4096" in msg and f"{limits.MAX_PRIMITIVE_VERTICES:,}" in msg
    with pytest.raises(ValueError, match="divisions=4096"):
        build("plane", divisions=4096)
    assert build("sphere", slices=64, stacks=32).vertex_count == 65 * 33


# 12: check_readable and its messages --------------------------------------------------------------

def test_check_readable_messages(tmp_path):
    ok = tmp_path / "ok.obj"
    ok.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert files.check_readable(str(ok)) == ok.resolve()
    os.mkfifo(tmp_path / "pipe.obj")
    (tmp_path / "dir.obj").mkdir()
    os.symlink("/dev/zero", tmp_path / "dev.obj")
    os.symlink(tmp_path / "pipe.obj", tmp_path / "link.obj")
    os.symlink(tmp_path / "gone.obj", tmp_path / "broken.obj")
    (tmp_path / "a.xyz").write_text("x")
    cases = {
        "pipe.obj": "is a FIFO, not a regular file",
        "link.obj": "is a FIFO, not a regular file",
        "dir.obj": "is a folder",
        "dev.obj": "is a device, not a regular file",
        "missing.obj": "does not exist",
        "broken.obj": "is a broken symlink",
        "a.xyz": "unknown mesh type .xyz",
    }
    for name, words in cases.items():
        with pytest.raises(ValueError) as info:
            bounded(files.check_readable, str(tmp_path / name))
        assert words in str(info.value) and name in str(info.value)
    with pytest.raises(ValueError, match="is outside the folder"):
        files.check_readable("../ok.obj", within=tmp_path / "dir.obj")
    with pytest.raises(ValueError, match="name is empty"):
        files.check_readable("")
    with pytest.raises(ValueError, match="unknown image or material type .obj"):
        files.check_readable(ok, ("image", "material"))


def test_large_files_are_refused_by_size(tmp_path):
    big = tmp_path / "big.stl"
    with open(big, "wb") as f:  # sparse: no disk used
        f.truncate(limits.MAX_MESH_FILE_BYTES + 1)
    assert "is larger than the 512 MB limit" in refused(big)


def test_fifo_mesh_does_not_hang(tmp_path):
    os.mkfifo(tmp_path / "m.obj")
    assert "is a FIFO, not a regular file" in refused(tmp_path / "m.obj", fifos=[tmp_path / "m.obj"])


def _obj(tmp_path, header):
    p = tmp_path / "m.obj"
    p.write_text(header + "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n")
    return p


def test_obj_mtllib_fifo_folder_device_outside(tmp_path):
    os.mkfifo(tmp_path / "pipe.mtl")
    m = _obj(tmp_path, "mtllib pipe.mtl\n")
    msg = refused(m, fifos=[tmp_path / "pipe.mtl"])
    assert "'m.obj'" in msg and "material file 'pipe.mtl' is a FIFO, not a regular file" in msg
    (tmp_path / "dir.mtl").mkdir()
    assert "'dir.mtl' is a folder" in refused(_obj(tmp_path, "mtllib dir.mtl\n"))
    os.symlink("/dev/zero", tmp_path / "zero.mtl")
    assert "is outside the folder" in refused(_obj(tmp_path, "mtllib zero.mtl\n"))
    (tmp_path.parent / "up.mtl").write_text("newmtl a\n")
    assert "is outside the folder" in refused(_obj(tmp_path, "mtllib ../up.mtl\n"))


def test_obj_texture_fifo_and_missing_material_is_skipped(tmp_path):
    os.mkfifo(tmp_path / "tex.png")
    (tmp_path / "a.mtl").write_text("newmtl a\nKd 1 1 1\nmap_Kd -s 1 1 1 tex.png\n")
    msg = imported_with_warning(_obj(tmp_path, "mtllib a.mtl\n"), fifos=[tmp_path / "tex.png"])
    assert "image file 'tex.png' is a FIFO, not a regular file" in msg
    mesh = bounded(load_mesh, _obj(tmp_path, "mtllib nothere.mtl\n"))  # a missing material is skipped
    assert mesh.triangle_count == 1


def _gltf(tmp_path):
    out = trimesh.creation.box().export(file_type="gltf")
    for name, data in out.items():
        (tmp_path / name).write_bytes(data)
    return tmp_path / "model.gltf"


def test_gltf_buffer_fifo_missing_and_url(tmp_path):
    g = _gltf(tmp_path)
    assert bounded(load_mesh, g).triangle_count == 12
    tree = json.loads(g.read_text())
    bin0 = tree["buffers"][0]["uri"]
    (tmp_path / bin0).unlink()
    os.mkfifo(tmp_path / bin0)
    msg = refused(g, fifos=[tmp_path / bin0])
    assert f"buffer file '{bin0}' is a FIFO, not a regular file" in msg
    (tmp_path / bin0).unlink()
    assert f"buffer file '{bin0}' does not exist" in refused(g)
    tree["buffers"][0]["uri"] = "http://example.invalid/b.bin"
    g.write_text(json.dumps(tree))
    assert "is a URL" in refused(g)
    tree["buffers"][0]["uri"] = "/etc/passwd.bin"
    g.write_text(json.dumps(tree))
    assert "does not exist" in refused(g) or "outside" in refused(g)


def test_gltf_image_fifo(tmp_path):
    g = _gltf(tmp_path)
    tree = json.loads(g.read_text())
    tree["images"] = [{"uri": "tex%20a.png"}]
    g.write_text(json.dumps(tree))
    os.mkfifo(tmp_path / "tex a.png")
    # (no material uses the image: the mesh imports untextured, and nothing opened the FIFO)
    assert imported(g, fifos=[tmp_path / "tex a.png"]).mesh.triangle_count == 12


def test_glb_external_buffer_fifo(tmp_path):
    glb = trimesh.creation.box().export(file_type="glb")
    jlen = struct.unpack_from("<I", glb, 12)[0]
    tree = json.loads(glb[20:20 + jlen])
    tree["buffers"].append({"uri": "ext.bin", "byteLength": 4})
    js = json.dumps(tree).encode()
    js += b" " * (-len(js) % 4)
    rest = glb[20 + jlen:]
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + rest
    (tmp_path / "m.glb").write_bytes(b"glTF" + struct.pack("<II", 2, 12 + len(body)) + body)
    os.mkfifo(tmp_path / "ext.bin")
    assert "'ext.bin' is a FIFO" in refused(tmp_path / "m.glb", fifos=[tmp_path / "ext.bin"])


def test_3mf_zip_bomb_is_refused_before_extraction(tmp_path):
    good = trimesh.creation.box().export(file_type="3mf")
    (tmp_path / "ok.3mf").write_bytes(good)
    assert bounded(load_mesh, tmp_path / "ok.3mf").triangle_count == 12
    # declare 4.2 GB for the first member in the central directory (what zipfile trusts)
    data = bytearray(good)
    cd = data.find(b"PK\x01\x02")
    struct.pack_into("<I", data, cd + 24, 0xFA000000)
    (tmp_path / "bomb.3mf").write_bytes(bytes(data))
    msg = refused(tmp_path / "bomb.3mf")
    assert "bomb.3mf" in msg and "2048 MB decompressed limit" in msg
    (tmp_path / "notzip.3mf").write_bytes(b"hello")
    assert "not a valid zip archive" in refused(tmp_path / "notzip.3mf")
    many = tmp_path / "many.3mf"
    with zipfile.ZipFile(many, "w") as z:
        for i in range(limits.MAX_ARCHIVE_MEMBERS + 1):
            z.writestr(f"{i}", b"")
    assert "archive members" in refused(many)


def test_dae_with_xml_entities_is_refused(tmp_path):
    dae = trimesh.creation.box().export(file_type="dae")
    head, _, tail = dae.partition(b"?>")
    bomb = head + b'?>\n<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;">]>' + tail
    (tmp_path / "b.dae").write_bytes(bomb)
    assert "declares XML entities" in refused(tmp_path / "b.dae")


def test_unknown_suffix_and_archive_suffixes(tmp_path):
    (tmp_path / "x.zip").write_bytes(b"PK\x05\x06" + bytes(18))
    assert "unknown mesh type .zip" in refused(tmp_path / "x.zip")
    assert "unknown mesh type .xyz" in refused(tmp_path / "x.xyz")


def test_resolver_refuses_what_trimesh_asks_for(tmp_path):
    (tmp_path / "m.obj").write_text("v 0 0 0\n")
    os.mkfifo(tmp_path / "p.png")
    r = files.GuardedResolver(tmp_path / "m.obj")
    with pytest.raises(FileNotFoundError):  # a refused image is as good as missing: untextured
        bounded(r.get, "p.png", fifos=[tmp_path / "p.png"])
    os.mkfifo(tmp_path / "p.mtl")
    with pytest.raises(ValueError, match="is a FIFO"):  # a material is still refused
        bounded(r.get, "p.mtl", fifos=[tmp_path / "p.mtl"])
    with pytest.raises(FileNotFoundError):
        r.get("none.png")
    with pytest.raises(ValueError, match="unknown"):
        r.get("m.obj")
    with pytest.raises(ValueError):
        r.write("x.png", b"")
    assert list(r.keys()) == []


def test_instancing_bomb_is_refused_before_flattening(tmp_path):
    scene = trimesh.Scene()
    scene.add_geometry(trimesh.creation.icosphere(5), geom_name="s", node_name="n0")  # 20480 faces
    for i in range(1, 1000):
        scene.graph.update(frame_to=f"n{i}", frame_from=scene.graph.base_frame, geometry="s")
    (tmp_path / "inst.glb").write_bytes(scene.export(file_type="glb"))  # 0.4 MB, 20 M triangles
    msg = refused(tmp_path / "inst.glb")
    assert "20,480,000 triangles" in msg and f"{limits.MAX_MESH_TRIANGLES:,}" in msg


def test_a_zip_bomb_named_dae_is_refused(tmp_path):
    """pycollada unpacks any .dae that is a zip: the declared sizes are checked first."""
    dae = trimesh.creation.box().export(file_type="dae")
    zpath = tmp_path / "z.dae"
    with zipfile.ZipFile(zpath, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("box.dae", dae)
    assert bounded(load_mesh, zpath).triangle_count == 12  # a ZAE named .dae still loads
    data = bytearray(zpath.read_bytes())
    struct.pack_into("<I", data, data.find(b"PK\x01\x02") + 24, 0xFA000000)  # declare 4.2 GB
    zpath.write_bytes(bytes(data))
    assert "2048 MB decompressed limit" in refused(zpath)


def test_references_are_bounded_in_total(tmp_path, monkeypatch):
    monkeypatch.setattr(files, "MAX_DECOMPRESSED_BYTES", 20 * limits.MB)  # small, to stay cheap
    g = _gltf(tmp_path)
    tree = json.loads(g.read_text())
    bin0 = tree["buffers"][0]["uri"]
    with open(tmp_path / bin0, "r+b") as f:
        f.truncate(6 * limits.MB)
    r = files.GuardedResolver(g)
    with pytest.raises(ValueError, match="more than the 20 MB limit"):
        for _ in range(4):  # one file named again and again counts each time trimesh reads it
            r.get(bin0)
    with open(tmp_path / bin0, "r+b") as f:
        f.truncate(21 * limits.MB)
    assert "more than the 20 MB limit" in refused(g)


def test_ply_texture_file_fifo(tmp_path):
    ply = trimesh.creation.box().export(file_type="ply", encoding="ascii")
    ply = ply.replace(b"ascii 1.0\n", b"ascii 1.0\ncomment TextureFile pipe.png\n", 1)
    (tmp_path / "m.ply").write_bytes(ply)
    os.mkfifo(tmp_path / "pipe.png")
    model = imported(tmp_path / "m.ply", fifos=[tmp_path / "pipe.png"])  # (no uvs: no texture)
    assert model.mesh.triangle_count == 12


def test_an_obj_face_with_a_missing_vertex_says_so(tmp_path):
    from renderer.geometry.load import load_mesh

    p = tmp_path / "bad.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(ValueError, match="a face refers to a vertex the file does not have"):
        load_mesh(p)
