"""The file fixes of the new-user trial: embedded-image limits that save and load agree on,
image bytes kept when their file is gone, references into sibling folders, one-name messages."""

import json
import os

import pytest

from renderer.scene import Texture, loads


def _scene_json(nodes):
    return json.dumps({"format": "frustum-scene", "version": 2, "root": "r", "nodes": nodes})


# image messages name the bare file, whatever the problem --------------------------------------
def test_image_messages_name_the_bare_file_for_a_fifo_as_for_a_corrupt_file(tmp_path):
    img = tmp_path / "img"
    img.mkdir()
    os.mkfifo(img / "fifo.png")
    (img / "corrupt.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"junk" * 20)
    nodes = [{"id": "r", "kind": "group", "children": ["a", "b"]},
             {"id": "a", "kind": "texture", "name": "pipe", "image": "img/fifo.png"},
             {"id": "b", "kind": "texture", "name": "bad", "image": "img/corrupt.png"}]
    warnings = []
    loads(_scene_json(nodes), tmp_path, "f.json", warnings=warnings)
    assert len(warnings) == 2
    assert "fifo.png" in warnings[0] and "FIFO" in warnings[0]
    assert "corrupt.png" in warnings[1]
    assert all(str(img) not in w for w in warnings), warnings
    # choosing the FIFO in the inspector (Texture.set_image) says it the same way
    t = Texture()
    with pytest.raises(ValueError) as exc:
        t.set_image(str(img / "fifo.png"))
    assert "fifo.png" in str(exc.value) and str(img) not in str(exc.value)
