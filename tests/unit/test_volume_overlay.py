"""The bounding-volume overlay's geometry: box edges join the volumes' corners, sphere circles
lie at the radius, the frozen frustum's corners are the NDC cube's, and the overlay is rebuilt
only when what it shows changed."""

import itertools
from types import SimpleNamespace

import numpy as np
import pytest

from renderer import math as fm
from renderer.volume_overlay import (
    BOX_EDGES,
    VolumeOverlay,
    box_corners,
    boxes_mesh,
    depth_color,
    frustum_corners,
    frustum_mesh,
    spheres_mesh,
)


def _edge_set(mesh):
    p = mesh.positions.astype(np.float64)
    return {tuple(sorted((tuple(np.round(p[a], 4)), tuple(np.round(p[b], 4))))) for a, b in mesh.indices}


def _brute_box_edges(lo, hi, m=None):
    """Every pair of the 8 corners differing in exactly one coordinate, through ``m``."""
    m = np.eye(4) if m is None else m
    bits = list(itertools.product((0, 1), repeat=3))
    corners = [np.array([(lo, hi)[b][j] for j, b in enumerate(bs)]) for bs in bits]
    out = set()
    for (ba, a), (bb, b) in itertools.combinations(zip(bits, corners, strict=True), 2):
        if sum(x != y for x, y in zip(ba, bb, strict=True)) == 1:
            wa, wb = fm.transform_point(m, a), fm.transform_point(m, b)
            out.add(tuple(sorted((tuple(np.round(wa, 4)), tuple(np.round(wb, 4))))))
    return out


def test_box_edges_are_the_twelve_edges_between_the_corners():
    rng = np.random.default_rng(3)
    lo = rng.uniform(-5, 0, (4, 3))
    hi = lo + rng.uniform(0.1, 3, (4, 3))
    mesh = boxes_mesh(box_corners(lo, hi), depths=[0, 1, 2, 3])
    assert mesh.mode == "lines"
    assert len(mesh.indices) == 4 * 12
    want = set().union(*(_brute_box_edges(lo[k], hi[k]) for k in range(4)))
    assert _edge_set(mesh) == want
    # every vertex is a corner of its box: each coordinate is lo or hi
    p = mesh.positions.reshape(4, 8, 3)
    assert np.all(np.isclose(p, lo[:, None]) | np.isclose(p, hi[:, None]))


def test_oriented_box_corners_go_through_the_matrix():
    m = fm.translate(1, 2, 3) @ fm.rotate(30, 1, 1, 0) @ fm.scale(2, 1, 0.5)
    lo, hi = np.array([[-1.0, -2, -3]]), np.array([[1.0, 0.5, 3]])
    c = box_corners(lo, hi, m[None])
    mesh = boxes_mesh(c)
    assert _edge_set(mesh) == _brute_box_edges(lo[0], hi[0], m)
    # the edges along local x are 2 * (hi - lo).x long (scale 2 along x)
    p = c[0]
    for a, b in BOX_EDGES:
        d = np.flatnonzero(np.abs(np.array([(a >> 2) & 1, (a >> 1) & 1, a & 1])
                                  - np.array([(b >> 2) & 1, (b >> 1) & 1, b & 1])))
        assert len(d) == 1
        length = np.linalg.norm(p[a] - p[b])
        assert length == pytest.approx((hi - lo)[0, d[0]] * (2, 1, 0.5)[d[0]])


def test_box_colours_follow_depth():
    c = box_corners(np.zeros((2, 3)), np.ones((2, 3)))
    mesh = boxes_mesh(c, depths=[1, 4])
    col = mesh.colors.reshape(2, 8, 4)
    assert np.allclose(col[0], depth_color(1)) and np.allclose(col[1], depth_color(4))
    assert not np.allclose(depth_color(1), depth_color(4))
    assert boxes_mesh(np.zeros((0, 8, 3))) is None


def test_sphere_circles_lie_at_the_radius_in_three_planes():
    centers = np.array([[0.0, 0, 0], [3, -1, 2]])
    radii = np.array([1.0, 0.25])
    seg = 32
    mesh = spheres_mesh(centers, radii, depths=[0, 2], segments=seg)
    p = mesh.positions.astype(np.float64).reshape(2, 3, seg, 3)
    for k in range(2):
        d = p[k] - centers[k]
        assert np.allclose(np.linalg.norm(d, axis=-1), radii[k], atol=1e-6)
        # circle 0 in the xy plane (z = centre's z), 1 in yz (x fixed), 2 in zx (y fixed)
        assert np.allclose(d[0, :, 2], 0, atol=1e-6)
        assert np.allclose(d[1, :, 0], 0, atol=1e-6)
        assert np.allclose(d[2, :, 1], 0, atol=1e-6)
    # closed loops: 3 * seg segments a sphere, each vertex in exactly two of them
    assert len(mesh.indices) == 2 * 3 * seg
    assert np.all(np.bincount(mesh.indices.ravel(), minlength=len(mesh.positions)) == 2)


def test_frustum_corners_are_the_ndc_cube():
    view = fm.look_at((3, 2, 5), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(50.0, 1.5, 0.5, 20.0)
    vp = proj @ view
    c = frustum_corners(vp)
    ndc = np.array([fm.transform_point(vp, x) for x in c])
    assert np.allclose(np.abs(ndc), 1.0, atol=1e-9)
    eye, fwd = np.array([3.0, 2, 5]), fm.normalize((-3.0, -2, -5))
    assert np.allclose((c[[0, 2, 4, 6]] - eye) @ fwd, 0.5)  # z = -1: the near plane, 0.5 ahead
    assert np.allclose((c[[1, 3, 5, 7]] - eye) @ fwd, 20.0)  # z = +1: the far plane
    assert len(frustum_mesh(vp).indices) == 12
    with pytest.raises(ValueError, match="viewproj"):
        frustum_corners(np.eye(3))


class _Source:
    """A stand-in volume source with fixed volumes (for the cache logic only)."""

    def __init__(self):
        self.calls = 0

    def volumes(self, depth, kind="box"):
        self.calls += 1
        if kind == "box":
            return SimpleNamespace(corners=box_corners(np.zeros((depth + 1, 3)), np.ones((depth + 1, 3))))
        return SimpleNamespace(center=np.zeros((depth + 1, 3)), radius=np.ones(depth + 1))


def test_overlay_rebuilds_only_when_what_it_shows_changes():
    src = _Source()
    ov = VolumeOverlay()
    assert ov.update(src, key=1) and ov.empty and src.calls == 0  # off: nothing asked for
    ov.set_view("box", 2)
    assert ov.update(src, key=1) and ov.count == 3 and src.calls == 1
    assert not ov.update(src, key=1) and src.calls == 1  # same frame again: no work
    assert ov.update(src, key=2) and src.calls == 2  # the scene moved
    ov.set_view("sphere", 2)
    assert ov.update(src, key=2) and ov.mesh is not None and ov.count == 3
    vp = fm.perspective(45, 1, 1, 10) @ fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))
    assert ov.update(src, key=2, frozen=vp) and ov.frozen_mesh is not None
    assert not ov.update(src, key=2, frozen=vp.copy())
    assert len(ov.scene.root.children) == 2
    with pytest.raises(ValueError, match="kind"):
        ov.set_view("cone", 1)
    with pytest.raises(ValueError, match="depth"):
        ov.set_view("box", -1)
