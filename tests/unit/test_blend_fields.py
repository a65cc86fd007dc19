"""The blending fields of RenderState: OpenGL's defaults, validation that names the field, which
are uniform-only, and the scene file (they save and load; files without them still load)."""

import json

import pytest

from renderer.scene import STATE_DEFAULTS, Geometry, Group, RenderState, Scene, dumps, loads
from renderer.scene.state import ALPHA_FUNCS, BLEND_FACTORS, BLEND_PRESETS, UNIFORM_STATE_FIELDS

NEW = ("blend", "blend_src", "blend_dst", "blend_color", "alpha_test", "alpha_ref", "depth_write")


def test_scene_defaults_are_opengls():
    # glDisable(GL_BLEND), glBlendFunc(GL_ONE, GL_ZERO), glBlendColor(0, 0, 0, 0),
    # glAlphaFunc(GL_ALWAYS, 0), glDepthMask(GL_TRUE)
    assert {k: STATE_DEFAULTS[k] for k in NEW} == {
        "blend": False, "blend_src": "one", "blend_dst": "zero", "blend_color": (0.0, 0.0, 0.0, 0.0),
        "alpha_test": "always", "alpha_ref": 0.0, "depth_write": True}
    rs = RenderState("r")
    assert all(getattr(rs, k) is None for k in NEW)  # a node inherits them


def test_every_glblendfunc_factor_and_alpha_func_is_offered():
    assert len(BLEND_FACTORS) == 15 and len(set(BLEND_FACTORS)) == 15
    assert set(ALPHA_FUNCS) == {"never", "less", "equal", "lequal", "greater", "notequal", "gequal",
                                "always"}
    for src, dst in BLEND_PRESETS.values():
        RenderState("r", blend_src=src, blend_dst=dst)  # every preset is a valid pair


@pytest.mark.parametrize("field, value, words", [
    ("blend_dst", "src_alpha_saturate", "blend_dst"),  # a source factor only, as in OpenGL
    ("blend_src", "half", "blend_src"),
    ("alpha_test", "sometimes", "alpha_test"),
    ("alpha_ref", 1.5, "alpha_ref"),
    ("alpha_ref", -0.1, "alpha_ref"),
    ("blend", "yes", "blend"),
    ("depth_write", 1, "depth_write"),
])
def test_bad_values_are_refused_naming_the_field(field, value, words):
    rs = RenderState("r")
    with pytest.raises(ValueError, match=words):
        setattr(rs, field, value)
    assert getattr(rs, field) is None  # nothing half-applied


def test_which_fields_rebuild():
    assert {"blend_src", "blend_dst", "blend_color", "alpha_ref", "depth_write"} <= UNIFORM_STATE_FIELDS
    assert not {"blend", "alpha_test"} & UNIFORM_STATE_FIELDS
    root = Group("root")
    rs = root.add_child(RenderState("glass"))
    rs.add_child(Geometry("cube"))
    scene = Scene(root)
    v = scene.state_version
    rs.set_fields(blend_src="src_alpha", blend_dst="one_minus_src_alpha", alpha_ref=0.3,
                  blend_color=(1, 0, 0, 0.5), depth_write=False)
    assert scene.state_version == v  # uniform-only: no rebuild
    rs.blend = True
    assert scene.state_version > v
    v = scene.state_version
    rs.alpha_test = "greater"
    assert scene.state_version > v


def _scene():
    root = Group("root")
    rs = root.add_child(RenderState("glass", blend=True, blend_src="src_alpha",
                                    blend_dst="one_minus_src_alpha", alpha_test="gequal",
                                    alpha_ref=0.25, depth_write=False, blend_color=(0.1, 0.2, 0.3, 0.4)))
    rs.add_child(Geometry("sphere", color=(1, 0, 0, 0.5)))
    scene = Scene(root)
    scene.settings.blend_dst = "one"
    scene.settings.alpha_ref = 0.75
    return scene, rs


def test_the_fields_save_and_load():
    scene, rs = _scene()
    back = loads(dumps(scene))
    rs2 = next(n for n in back.nodes if n.kind == "render_state")
    assert rs2.overrides() == rs.overrides()
    assert back.settings.blend_dst == "one" and back.settings.alpha_ref == 0.75
    assert back.settings.blend is False


def test_a_file_without_them_still_loads():
    scene, rs = _scene()
    data = json.loads(dumps(scene))
    for k in NEW:
        data["settings"].pop(k, None)
        for d in data["nodes"]:
            d.pop(k, None)
    back = loads(json.dumps(data))
    rs2 = next(n for n in back.nodes if n.kind == "render_state")
    assert all(getattr(rs2, k) is None for k in NEW)
    assert {k: getattr(back.settings, k) for k in NEW} == {k: STATE_DEFAULTS[k] for k in NEW}


def test_a_bad_value_in_a_file_names_the_field():
    scene, _ = _scene()
    data = json.loads(dumps(scene))
    data["settings"]["blend_src"] = "two"
    with pytest.raises(ValueError, match="blend_src"):
        loads(json.dumps(data))
