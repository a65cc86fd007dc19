"""Every built-in example exported to .glb and to .gltf passes the Khronos glTF validator with
no errors (and no warnings), and the validator does catch a broken file (so the check can fail)."""

from __future__ import annotations

import json
import struct

import pytest

from renderer.examples import EXAMPLES, build_example
from renderer.interchange.gltf_write import write_gltf
from tests.support.gltf_validator import validate


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gltf")
    files = {}
    for key in EXAMPLES:
        scene = build_example(key)
        for suffix in (".glb", ".gltf"):
            path = folder / f"{key}{suffix}"
            write_gltf(scene, path)
            files[(key, suffix)] = path
    found = validate(files.values())
    return {k: found[str(p)] for k, p in files.items()}


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
@pytest.mark.parametrize("key", list(EXAMPLES))
def test_example_passes_the_validator(reports, key, suffix):
    r = reports[(key, suffix)]
    assert r["errors"] == 0, r["messages"]
    assert r["warnings"] == 0, r["messages"]


def _glb_json(path):
    data = path.read_bytes()
    (n,) = struct.unpack_from("<I", data, 12)
    return data, json.loads(data[20:20 + n]), n


def test_the_validator_reports_a_broken_file(tmp_path):
    """A wrong POSITION max and an accessor past its buffer view are errors it names."""
    path = tmp_path / "ok.glb"
    write_gltf(build_example("6"), path)
    data, doc, n = _glb_json(path)
    doc["accessors"][0]["max"] = [v + 1.0 for v in doc["accessors"][0]["max"]]
    doc["accessors"][1]["count"] *= 50
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + data[20 + n:]
    bad = tmp_path / "bad.glb"
    bad.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    r = validate([bad, path])
    assert r[str(path)]["errors"] == 0
    broken = r[str(bad)]
    assert broken["errors"] >= 2
    text = " ".join(broken["messages"])
    assert "ACCESSOR_MAX_MISMATCH" in text and "/accessors/1" in text
