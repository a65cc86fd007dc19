"""OpenGL's primitive types as triangles, segments and points in OpenGL's order
(``renderer.geometry.draw_modes``), and the ``Shape`` node that draws them (saved and loaded)."""

import pytest

from renderer.examples import EXAMPLES, build_example
from renderer.geometry import draw_modes as dm
from renderer.gl.draw_state import node_states
from renderer.scene import STATE_DEFAULTS, Group, Scene, SceneFormatError, Shape, dumps, loads


def _t(mode, n, flat=False):
    return [tuple(int(x) for x in t) for t in dm.triangles(mode, n, flat)]


def _l(fn, mode, n):
    return [tuple(int(x) for x in t) for t in fn(mode, n)]


def test_triangles_in_opengl_order_with_the_provoking_vertex_last():
    assert _t("triangles", 7) == [(0, 1, 2), (3, 4, 5)]  # the seventh vertex is dropped
    assert _t("triangle_strip", 6) == [(0, 1, 2), (2, 1, 3), (2, 3, 4), (4, 3, 5)]
    assert _t("triangle_fan", 5) == [(0, 1, 2), (0, 2, 3), (0, 3, 4)]
    # a polygon: a fan from vertex 0, which is the provoking vertex (last in each triangle)
    assert _t("polygon", 5) == [(1, 2, 0), (2, 3, 0), (3, 4, 0)]
    # quads as Mesa splits them: smooth along 0-2, flat along 1-3 (provoking vertex 3 last)
    assert _t("quads", 9) == [(0, 1, 2), (0, 2, 3), (4, 5, 6), (4, 6, 7)]
    assert _t("quads", 8, flat=True) == [(0, 1, 3), (1, 2, 3), (4, 5, 7), (5, 6, 7)]
    # a quad strip's quad (0, 1, 3, 2): both triangles end with its provoking vertex 3
    assert _t("quad_strip", 7) == [(2, 0, 3), (0, 1, 3), (4, 2, 5), (2, 3, 5)]
    assert _t("quad_strip", 6, flat=True) == _t("quad_strip", 6)


def test_windings_follow_the_primitive():
    """Every triangle of a counter-clockwise convex fan, polygon, strip, quad strip or quads
    listed counter-clockwise is counter-clockwise."""
    import math

    ring = [(math.cos(a), math.sin(a)) for a in (2 * math.pi * k / 6 for k in range(6))]
    strip = [(x, y) for i in range(4) for (x, y) in ((i, 1.0), (i, 0.0))]  # (top, bottom) pairs
    for mode, pts in (("polygon", ring), ("triangle_fan", ring), ("quads", ring[:4]),
                      ("quad_strip", strip), ("triangle_strip", strip)):
        for a, b, c in dm.triangles(mode, len(pts)):
            (ax, ay), (bx, by), (cx, cy) = pts[a], pts[b], pts[c]
            assert (bx - ax) * (cy - ay) - (by - ay) * (cx - ax) > 0, (mode, a, b, c)


def test_segments_and_points():
    assert _l(dm.lines, "lines", 5) == [(0, 1), (2, 3)]
    assert _l(dm.lines, "line_strip", 4) == [(0, 1), (1, 2), (2, 3)]
    assert _l(dm.lines, "line_loop", 3) == [(0, 1), (1, 2), (2, 0)]  # closing segment ends at 0
    assert _l(dm.lines, "line_loop", 2) == [(0, 1), (1, 0)]
    assert _l(dm.points, "points", 3) == [(0,), (1,), (2,)]
    assert dm.lines("triangles", 6).shape == (0, 2) and dm.triangles("lines", 6).shape == (0, 3)


@pytest.mark.parametrize("mode", dm.DRAW_MODES)
def test_short_lists_draw_nothing(mode):
    short = {"points": 0, "lines": 1, "line_strip": 1, "line_loop": 1, "triangles": 2,
             "triangle_strip": 2, "triangle_fan": 2, "quads": 3, "quad_strip": 3, "polygon": 2}[mode]
    for n in range(short + 1):
        assert dm.primitive_count(mode, n) == 0
        mesh = dm.shape_mesh(mode, [(float(i), 0.0, 0.0) for i in range(n)])
        assert len(mesh.indices) == 0
        if mesh.edges is not None:
            assert len(mesh.edges) == 0


def test_polygon_edges_are_outlines_without_diagonals():
    assert _l(dm.polygon_edges, "quads", 8) == [(0, 1), (1, 2), (2, 3), (3, 0),
                                                (4, 5), (5, 6), (6, 7), (7, 4)]
    assert _l(dm.polygon_edges, "quad_strip", 6) == [(0, 1), (1, 3), (3, 2), (2, 0),
                                                     (2, 3), (3, 5), (5, 4), (4, 2)]
    assert _l(dm.polygon_edges, "polygon", 4) == [(0, 1), (1, 2), (2, 3), (3, 0)]
    assert _l(dm.polygon_edges, "triangles", 3) == [(0, 1), (1, 2), (2, 0)]
    assert dm.shape_mesh("triangles", [(0, 0, 0)] * 3).edges is None  # drawn by glPolygonMode
    assert dm.primitive_count("quad_strip", 7) == 2 and dm.primitive_count("polygon", 3) == 1


def test_shape_mesh_carries_the_vertex_attributes():
    rows = [(0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0), (1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0),
            (1, 1, 0, 0, 0, 1, 0.5, 0, 0, 1, 1, 1), (0, 1, 0)]
    m = dm.shape_mesh("quads", rows)
    assert m.mode == "triangles" and m.colors[2].tolist() == [0, 0, 1, 0.5]
    assert m.colors[3].tolist() == [1, 1, 1, 1] and m.uvs[1].tolist() == [1, 0]
    # a vertex given as x y z takes OpenGL's initial normal (0, 0, 1), as the vertex table's new
    # rows do (it was (0, 0, 0): NaN or black when lit; found in review)
    assert m.normals[3].tolist() == [0, 0, 1] and m.uvs[3].tolist() == [0, 0]
    assert dm.shape_mesh("line_loop", rows).mode == "lines"
    assert dm.shape_mesh("points", rows).mode == "points"


@pytest.mark.parametrize("bad", ["abc", [(1, 2)], [(1, 2, "x")], [(1, 2, float("nan"))],
                                 [(True, 0, 0)], 5, [[0] * 13]])
def test_bad_vertices_are_one_line_errors(bad):
    with pytest.raises(ValueError) as exc:
        Shape("points", bad, "S")
    assert "\n" not in str(exc.value) and "vertices" in str(exc.value)


def test_shape_round_trip_and_bad_values_in_a_file():
    root = Group("Root")
    scene = Scene(root)
    rows = [(0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0.25, 0.5), (1, 0, 0), (1, 1, 0.5), (0, 1, 0)]
    s = root.add_child(Shape("quad_strip", rows, "strip", point_size=3, line_width=2.5,
                             polygon_front="line", polygon_back="point", color=(1, 0, 0, 1)))
    back = loads(dumps(scene))
    (t,) = [n for n in back.nodes if isinstance(n, Shape)]
    assert (t.draw_mode, t.vertices, t.point_size, t.line_width, t.polygon_front, t.polygon_back) == \
        (s.draw_mode, s.vertices, 3.0, 2.5, "line", "point")
    assert t.id == s.id and t.kind == "geometry" and t.mesh.indices.tolist() == s.mesh.indices.tolist()
    text = dumps(scene)
    for old, new in (('"quad_strip"', '"quadz"'), ('"point_size": 3.0', '"point_size": -1'),
                     ('"polygon_back": "point"', '"polygon_back": "dots"')):
        assert old in text
        with pytest.raises(SceneFormatError) as exc:
            loads(text.replace(old, new))
        assert "\n" not in str(exc.value)


def test_edits_never_half_apply():
    s = Shape("triangles", [(0, 0, 0)] * 3, "T")
    before = s.vertices
    with pytest.raises(ValueError):
        s.vertices = [(0, 0, 0), (1, 2)]
    with pytest.raises(ValueError):
        s.draw_mode = "GL_TRIANGLES"
    assert s.vertices == before and s.draw_mode == "triangles"
    s.draw_mode = "polygon"
    assert len(s.mesh.indices) == 1
    s.vertices = s.vertices + ((0, 1, 0),)
    assert len(s.mesh.indices) == 2


def test_node_states_split_the_faces():
    st = dict(STATE_DEFAULTS)
    s = Shape("triangles", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], point_size=5, polygon_back="line")
    faces = node_states(s, st, {})
    assert [(f["cull"], f["polygon_mode"], f["edge_faces"]) for f in faces] == \
        [("front", "line", "back"), ("back", "fill", "front")]
    assert all(f["point_size"] == 5 for f in faces)
    assert [(f["cull"], f["polygon_mode"]) for f in node_states(s, {**st, "cull": "back"}, {})] == \
        [("back", "fill")]
    assert len(node_states(s, st, {"polygon_mode": "line"})) == 1  # the View menu beats it
    s.polygon_back = None
    assert node_states(s, st, {}) == [{**st, "point_size": 5.0, "polygon_mode": "fill"}]


def test_the_shapes_tutor_is_listed_with_its_section():
    ex = EXAMPLES["shapes"]
    assert ex.section.startswith("1.3.1")
    scene = build_example("shapes")
    modes = {n.draw_mode for n in scene.nodes if isinstance(n, Shape)}
    assert modes == set(dm.DRAW_MODES)
    assert loads(dumps(scene)).nodes.__len__() == len(scene.nodes)


@pytest.mark.parametrize("mode,n", [("quads", 8), ("quad_strip", 8), ("polygon", 6)])
@pytest.mark.parametrize("flat", [False, True])
def test_each_outline_edge_belongs_to_the_triangle_that_draws_it(mode, n, flat):
    tris = dm.triangles(mode, n, flat).tolist()
    edges = dm.polygon_edges(mode, n).tolist()
    owners = dm.edge_triangles(mode, n, flat).tolist()
    assert len(owners) == len(edges)
    for (a, b), t in zip(edges, owners, strict=True):
        assert {a, b} <= set(tris[t])
    prov = dm.edge_provoking(mode, n).tolist()
    assert all(p in tris[t] and tris[t][2] == p or mode == "quads" and not flat
               for p, t in zip(prov, owners, strict=True))


def test_flat_outlines_are_coloured_by_the_provoking_vertex():
    rows = [(0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0), (1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0),
            (1, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0, 0), (0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 0)]
    s = Shape("quads", rows)
    flat, smooth = s.mesh_for("flat"), s.mesh_for("gouraud")
    assert smooth.edges.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert (flat.colors[flat.edges.reshape(-1)] == flat.colors[3]).all()
    assert flat.positions[flat.edges[:, 1]].tolist() == flat.positions[[1, 2, 3, 0]].tolist()
    assert s.mesh_for("gouraud", unfilled=True).indices.tolist() == [[0, 1, 3], [1, 2, 3]]
    assert s.mesh_for("gouraud") is smooth  # cached while the vertices stay


def test_a_cloned_shape_keeps_its_fields_and_own_material():
    from renderer.scene import Material
    from renderer.scene.copy import clone

    s = Shape("polygon", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], "P", polygon_back="point", line_width=3,
              material=Material("m", diffuse=(1, 0, 0, 1)))
    c = clone(s)
    assert isinstance(c, Shape) and c.id != s.id
    assert (c.draw_mode, c.vertices, c.polygon_back, c.line_width) == \
        (s.draw_mode, s.vertices, "point", 3.0)
    assert c.material is not s.material and c.material.diffuse == (1.0, 0.0, 0.0, 1.0)


def test_view_culling_none_keeps_each_face_of_a_split_shape_to_its_own_mode():
    """With View > Culling none a shape's back faces stay in line mode and its front faces
    filled, as glPolygonMode(GL_FRONT/GL_BACK) does with culling off (the display's cull beat the
    faces' own, so both groups drew both faces; found in review)."""
    from renderer.gl.renderlist import build_render_list

    root = Group("root")
    root.add_child(Shape("triangles", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], polygon_back="line"))
    scene = Scene(root)
    for display in ({}, {"cull": "none"}, {"cull": "back"}):
        groups = build_render_list(scene, display).groups
        got = sorted((g.uniform_state()["cull"], g.uniform_state()["polygon_mode"]) for g in groups)
        want = [("back", "fill")] if display.get("cull") == "back" else [("back", "fill"), ("front", "line")]
        assert got == want, display


def test_a_draw_mode_that_is_not_a_name_is_a_one_line_error():
    with pytest.raises(ValueError, match="draw_mode"):
        Shape(5, [(0, 0, 0)])  # (it was AttributeError from naming the node; found in review)
