"""The course's primitives and the GLUT solids, as ``MeshData`` with normals and texture coords.

``course_sphere`` is the hand-built sphere of Example 1c: latitude quad strips from -80 to +80
degrees with ``step`` degrees per polygon, closed by a triangle fan at each pole
(``course_sphere_open`` leaves the ends open, figure 1.9b); its ``edges`` are the quad and fan
outlines, so wireframe shows what ``glPolygonMode(GL_LINE)`` showed.  Examples 5 and 6's
``Primitive::drawSphere`` is the same sphere with ``step = 360 / divisions`` and
``radius = size / 2``.

``color_cube`` and ``course_color_cube`` colour each corner as the course's appendix (4.2.1)
does: red where z > 0, green where x > 0, blue where y > 0 (corner 0, (-dia, dia, dia), is
magenta).  ``course_color_cube(dia)`` is the appendix's ``drawGLColorCube(dia)`` itself: ``dia``
is the half edge, and its eight shared corners are drawn as the quad strip 0 1 2 3 4 5 6 7 0 1
and the quads 0 2 4 6 (top) and 1 3 5 7 (bottom).  The
GLUT shapes follow freeglut's geometry (z is the axis of spheres, cones, cylinders and tori).
All triangles wind counter-clockwise seen from outside, OpenGL's front face.

``PRIMITIVES`` maps each name to its builder and parameter defaults; ``build(name, **params)``
validates the parameters and returns the mesh.  ``validate_params`` also refuses, before anything
is built, parameters that would make more than ``limits.MAX_PRIMITIVE_VERTICES`` (4 M) vertices:
a 4096 x 4096 sphere would need about 9 GB while it is built.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from .course_cube import COURSE_CUBE_CORNERS, course_color_cube
from .limits import MAX_PRIMITIVE_VERTICES
from .mesh import MeshData

__all__ = ["PRIMITIVES", "build", "course_sphere", "course_sphere_open", "sphere", "cube", "cone",
           "cylinder", "torus", "icosahedron", "color_cube", "course_color_cube", "COURSE_CUBE_CORNERS",
           "rgb_triangle", "plane"]


def _quad_grid(pos, nrm, uv, rows: int, cols: int):
    """Triangulate a (rows+1) x (cols+1) vertex grid laid out row-major; row r+1 is 'up'."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (r * (cols + 1) + c).ravel()
    b, d = a + 1, a + cols + 1
    e = d + 1
    tris = np.stack([np.stack([a, b, e], 1), np.stack([a, e, d], 1)], 1).reshape(-1, 3)
    edges = np.concatenate([np.stack([a, b], 1), np.stack([a, d], 1)])
    return pos, nrm, uv, tris, edges


def course_sphere(radius: float = 0.75, step: float = 10.0, closed: int = 1) -> MeshData:
    """The sphere of the course's ``drawGLSphere(radius, step)`` (Example 1c).

    Parameters
    ----------
    radius : float
        The sphere's radius.
    step : float
        Degrees of latitude and longitude per polygon: the loops run ``phi`` from -80 while
        ``phi < 80`` and ``theta`` from -180 while ``theta <= 180``, ``step`` at a time.
    closed : int
        1 closes the ends with the two triangle fans at +-80 degrees; 0 leaves them open, as
        the course's first listing does (figure 1.9b, the ``course_sphere_open`` primitive).
    """
    c = math.pi / 180.0
    phis = np.arange(-80.0, 80.0, step)
    phis = np.append(phis, phis[-1] + step)  # the end latitude of the last strip
    thetas = np.arange(-180.0, 180.0 + 1e-9, step)
    ph, th = np.meshgrid(phis * c, thetas * c, indexing="ij")
    x = np.sin(th) * np.cos(ph)
    y = np.cos(th) * np.cos(ph)
    z = np.sin(ph)
    unit = np.stack([x, y, z], -1).reshape(-1, 3)
    uv = np.stack([(th / (2 * math.pi) + 0.5), (ph / math.pi + 0.5)], -1).reshape(-1, 2)
    rows, cols = len(phis) - 1, len(thetas) - 1
    pos, nrm, uvs, tris, edges = _quad_grid(unit * radius, unit, uv, rows, cols)
    tris = tris[:, ::-1]  # theta runs clockwise seen from outside: flip to wind CCW
    if not closed:
        return MeshData(pos, tris, nrm, uvs, edges=edges,
                        name=f"course_sphere(r={radius:g}, step={step:g}, open)")
    # Close the ends with fans at -80 and +80 degrees, as the course does.
    ring = math.cos(80.0 * c)
    fan_pos, fan_nrm, fan_uv, fan_tris, fan_edges = [], [], [], [], []
    base = len(pos)
    for sign in (-1.0, 1.0):
        pole = base + len(fan_pos)
        fan_pos.append((0.0, 0.0, sign * radius))
        fan_nrm.append((0.0, 0.0, sign))
        fan_uv.append((0.5, 0.5 + sign * 0.5))
        first = base + len(fan_pos)
        for t in thetas * c:
            p = (math.sin(t) * ring, math.cos(t) * ring, sign * math.sin(80.0 * c))
            fan_pos.append(tuple(radius * v for v in p))
            fan_nrm.append(p)
            fan_uv.append((t / (2 * math.pi) + 0.5, 0.5 + sign * (80.0 / 180.0)))
        for i in range(len(thetas) - 1):
            a, b = first + i, first + i + 1
            # theta turns clockwise seen from +z: the top fan is (pole, b, a)
            fan_tris.append((pole, a, b) if sign < 0 else (pole, b, a))
            fan_edges += [(pole, a), (a, b)]
    pos = np.vstack([pos, fan_pos])
    nrm = np.vstack([nrm, fan_nrm])
    uvs = np.vstack([uvs, fan_uv])
    tris = np.vstack([tris, fan_tris])
    edges = np.vstack([edges, fan_edges])
    return MeshData(pos, tris, nrm, uvs, edges=edges, name=f"course_sphere(r={radius:g}, step={step:g})")


def course_sphere_open(radius: float = 0.75, step: float = 10.0) -> MeshData:
    """``drawGLSphere(radius, step)``'s quad strips alone, the ends not closed (figure 1.9b)."""
    return course_sphere(radius, step, closed=0)


def sphere(radius: float = 1.0, slices: int = 16, stacks: int = 16) -> MeshData:
    """``glutSolidSphere``: poles on the z axis, ``slices`` around it, ``stacks`` along it."""
    th = np.linspace(0.0, 2 * math.pi, slices + 1)
    ph = np.linspace(math.pi, 0.0, stacks + 1)  # from the -z pole up to +z
    P, T = np.meshgrid(ph, th, indexing="ij")
    unit = np.stack([np.cos(T) * np.sin(P), np.sin(T) * np.sin(P), np.cos(P)], -1).reshape(-1, 3)
    uv = np.stack([T / (2 * math.pi), 1.0 - P / math.pi], -1).reshape(-1, 2)
    pos, nrm, uvs, tris, edges = _quad_grid(unit * radius, unit, uv, stacks, slices)
    # drop the degenerate triangles at the poles
    p = pos[tris]
    area = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    tris = tris[area > 1e-12 * radius * radius]
    return MeshData(pos, tris, nrm, uvs, edges=edges, name=f"sphere(r={radius:g}, {slices}x{stacks})")


def _box_faces(size):
    h = np.asarray(size, dtype=np.float64) / 2.0
    faces = [  # (normal, u axis, v axis)
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    pos, nrm, uv, tris, edges = [], [], [], [], []
    for n, u, v in faces:
        n, u, v = (np.array(a, float) for a in (n, u, v))
        k = len(pos)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            pos.append((n + su * u + sv * v) * h)
            nrm.append(n)
            uv.append(((su + 1) / 2, (sv + 1) / 2))
        tris += [(k, k + 1, k + 2), (k, k + 2, k + 3)]
        edges += [(k, k + 1), (k + 1, k + 2), (k + 2, k + 3), (k + 3, k)]
    return np.array(pos), np.array(nrm), np.array(uv), np.array(tris), np.array(edges)


def cube(size: float = 1.0) -> MeshData:
    """``glutSolidCube(size)``: an axis-aligned cube of edge ``size`` centred on the origin."""
    pos, nrm, uv, tris, edges = _box_faces((size, size, size))
    return MeshData(pos, tris, nrm, uv, edges=edges, name=f"cube({size:g})")


def _course_colours(pos) -> np.ndarray:
    """The appendix's corner colours: (R, G, B) = (z > 0, x > 0, y > 0)."""
    return (np.asarray(pos)[:, [2, 0, 1]] > 0).astype(np.float64)


def color_cube(size: float = 1.0) -> MeshData:
    """The colour-cube exercise with faces of their own (for lighting and texture coordinates):
    an edge of ``size``, each corner coloured as the course's appendix colours it."""
    pos, nrm, uv, tris, edges = _box_faces((size, size, size))
    return MeshData(pos, tris, nrm, uv, colors=_course_colours(pos), edges=edges,
                    name=f"color_cube({size:g})")


def rgb_triangle() -> MeshData:
    """Example 1a: red apex (0, 1), green (0.87, -0.5), blue (-0.87, -0.5)."""
    pos = [(0.0, 1.0, 0.0), (0.87, -0.5, 0.0), (-0.87, -0.5, 0.0)]
    col = [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)]
    # The course lists the vertices clockwise; keep its order (front face is then the back).
    uv = [(0.5, 1.0), (1.0, 0.0), (0.0, 0.0)]
    return MeshData(pos, [(0, 1, 2)], [(0, 0, 1)] * 3, uv, colors=col,
                    edges=[(0, 1), (1, 2), (2, 0)], name="rgb_triangle")


def icosahedron(radius: float = 1.0) -> MeshData:
    """The Red Book icosahedron, one normal per face (Example 1k)."""
    X, Z = 0.525731112119133606, 0.850650808352039932
    v = np.array([(-X, 0, Z), (X, 0, Z), (-X, 0, -Z), (X, 0, -Z), (0, Z, X), (0, Z, -X),
                  (0, -Z, X), (0, -Z, -X), (Z, X, 0), (-Z, X, 0), (Z, -X, 0), (-Z, -X, 0)])
    t = np.array([(0, 4, 1), (0, 9, 4), (9, 5, 4), (4, 5, 8), (4, 8, 1), (8, 10, 1), (8, 3, 10),
                  (5, 3, 8), (5, 2, 3), (2, 7, 3), (7, 10, 3), (7, 6, 10), (7, 11, 6), (11, 0, 6),
                  (0, 1, 6), (6, 1, 10), (9, 0, 11), (9, 11, 2), (9, 2, 5), (7, 2, 11)])
    # The Red Book's normcrossprod(v0 - v1, v1 - v2) normal of each face.
    p = v[t]
    n = np.cross(p[:, 0] - p[:, 1], p[:, 1] - p[:, 2])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    # That normal is the counter-clockwise one; where it points inwards the Red Book's face
    # winds clockwise seen from outside, so reverse it: front faces (CCW) are the outside.
    outward = np.einsum("ij,ij->i", n, p.mean(axis=1)) > 0
    t = np.where(outward[:, None], t, t[:, ::-1])
    n = np.where(outward[:, None], n, -n)
    pos = (v[t] * radius).reshape(-1, 3)
    nrm = np.repeat(n, 3, axis=0)
    uv = np.tile([(0.0, 0.0), (1.0, 0.0), (0.5, 1.0)], (20, 1))
    idx = np.arange(60).reshape(20, 3)
    edges = np.concatenate([idx[:, [0, 1]], idx[:, [1, 2]], idx[:, [2, 0]]])
    return MeshData(pos, idx, nrm, uv, edges=edges, name="icosahedron")


def _revolve(profile, nprof, slices, name):
    """Revolve a (k, 2) profile of (radius, z) with profile normals (k, 2) about the z axis."""
    th = np.linspace(0, 2 * math.pi, slices + 1)
    r, z = profile[:, 0][:, None], profile[:, 1][:, None]
    ct, st = np.cos(th)[None], np.sin(th)[None]
    pos = np.stack([r * ct, r * st, np.broadcast_to(z, (len(profile), slices + 1))], -1).reshape(-1, 3)
    nr, nz = nprof[:, 0][:, None], nprof[:, 1][:, None]
    nrm = np.stack([nr * ct, nr * st, np.broadcast_to(nz, (len(profile), slices + 1))], -1).reshape(-1, 3)
    ln = np.linalg.norm(nrm, axis=1, keepdims=True)
    nrm = nrm / np.where(ln > 0, ln, 1)
    uv = np.stack(np.meshgrid(th / (2 * math.pi), np.linspace(0, 1, len(profile)))[::1], -1).reshape(-1, 2)
    pos, nrm, uv, tris, edges = _quad_grid(pos, nrm, uv, len(profile) - 1, slices)
    p = pos[tris]
    area = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    return pos, nrm, uv, tris[area > 1e-14], edges


def _disc(z, radius, slices, facing, offset):
    th = np.linspace(0, 2 * math.pi, slices + 1)
    pos = np.vstack([[0, 0, z], np.stack([radius * np.cos(th), radius * np.sin(th), np.full_like(th, z)], 1)])
    nrm = np.tile([0, 0, facing], (len(pos), 1))
    uv = np.vstack([[0.5, 0.5], np.stack([0.5 + 0.5 * np.cos(th), 0.5 + 0.5 * np.sin(th)], 1)])
    i = np.arange(slices) + 1 + offset
    tris = np.stack([np.full(slices, offset), i, i + 1], 1) if facing > 0 else \
        np.stack([np.full(slices, offset), i + 1, i], 1)
    edges = np.stack([i, i + 1], 1)
    return pos, nrm, uv, tris, edges


def _merge(parts, name, **kw):
    pos, nrm, uv, tris, edges, off = [], [], [], [], [], 0
    for p, n, u, t, e in parts:
        pos.append(p), nrm.append(n), uv.append(u), tris.append(t + off), edges.append(e + off)
        off += len(p)
    return MeshData(np.vstack(pos), np.vstack(tris), np.vstack(nrm), np.vstack(uv),
                    edges=np.vstack(edges), name=name, **kw)


def _shift(part, offset):
    p, n, u, t, e = part
    return p, n, u, t - offset, e - offset


def cone(base: float = 1.0, height: float = 2.0, slices: int = 16, stacks: int = 8) -> MeshData:
    """``glutSolidCone``: base disc of radius ``base`` at z = 0, apex at z = ``height``."""
    s = np.linspace(0, 1, stacks + 1)
    prof = np.stack([base * (1 - s), height * s], 1)
    slope = np.array([height, base]) / math.hypot(height, base)
    side = _revolve(prof, np.tile(slope, (stacks + 1, 1)), slices, "cone")
    cap = _shift(_disc(0.0, base, slices, -1, 0), 0)
    return _merge([side, cap], f"cone({base:g}, {height:g})")


def cylinder(radius: float = 1.0, height: float = 2.0, slices: int = 16, stacks: int = 1) -> MeshData:
    """``glutSolidCylinder``: from z = 0 to z = ``height``, closed at both ends."""
    s = np.linspace(0, 1, stacks + 1)
    prof = np.stack([np.full_like(s, radius), height * s], 1)
    side = _revolve(prof, np.tile([1.0, 0.0], (stacks + 1, 1)), slices, "cylinder")
    bottom = _disc(0.0, radius, slices, -1, 0)
    top = _disc(height, radius, slices, 1, 0)
    return _merge([side, bottom, top], f"cylinder({radius:g}, {height:g})")


def torus(inner: float = 0.25, outer: float = 1.0, sides: int = 16, rings: int = 32) -> MeshData:
    """``glutSolidTorus(innerRadius, outerRadius, nsides, rings)``: tube radius ``inner`` around a
    ring of radius ``outer`` in the xy plane."""
    ph = np.linspace(0, 2 * math.pi, sides + 1)  # around the tube
    th = np.linspace(0, 2 * math.pi, rings + 1)  # around the ring
    P, T = np.meshgrid(ph, th, indexing="ij")
    nrm = np.stack([np.cos(T) * np.cos(P), np.sin(T) * np.cos(P), np.sin(P)], -1)
    centre = np.stack([outer * np.cos(T), outer * np.sin(T), np.zeros_like(T)], -1)
    pos = (centre + inner * nrm).reshape(-1, 3)
    uv = np.stack([T / (2 * math.pi), P / (2 * math.pi)], -1).reshape(-1, 2)
    pos, nrm, uv, tris, edges = _quad_grid(pos, nrm.reshape(-1, 3), uv, sides, rings)
    return MeshData(pos, tris, nrm, uv, edges=edges, name=f"torus({inner:g}, {outer:g})")


def plane(width: float = 10.0, depth: float = 10.0, divisions: int = 10) -> MeshData:
    """A grid in the xz plane facing +y (the ground), ``divisions`` cells along each side."""
    xs = np.linspace(-width / 2, width / 2, divisions + 1)
    zs = np.linspace(depth / 2, -depth / 2, divisions + 1)
    Z, X = np.meshgrid(zs, xs, indexing="ij")
    pos = np.stack([X, np.zeros_like(X), Z], -1).reshape(-1, 3)
    nrm = np.tile([0.0, 1.0, 0.0], (len(pos), 1))
    uv = np.stack([(X + width / 2) / width, (depth / 2 - Z) / depth], -1).reshape(-1, 2)
    pos, nrm, uv, tris, edges = _quad_grid(pos, nrm, uv, divisions, divisions)
    return MeshData(pos, tris, nrm, uv, edges=edges, name=f"plane({width:g}x{depth:g})")


def _float(v) -> float:
    """``float(v)``, or NaN for what is not a number (the callers' range checks then refuse it,
    naming the parameter; ``float([1])`` alone would say neither which one nor the value)."""
    try:
        return float(v)
    except (TypeError, ValueError, OverflowError):
        return math.nan


def quote(v) -> str:
    """``repr(v)`` cut short: a message never repeats a huge value."""
    r = f"<{type(v).__name__} of {len(v):,} items>" if isinstance(v, str | list | dict) and len(v) > 600 \
        else repr(v)
    return r if len(r) <= 60 else r[:56] + " ..."


def _pos(name):
    def check(v):
        f = _float(v)
        if not (math.isfinite(f) and f > 0):
            raise ValueError(f"{name} must be a positive number, got {quote(v)}")
        return f
    return check


def _count(name, lo, hi=4096):
    def check(v):
        f = _float(v)
        if isinstance(v, bool) or not math.isfinite(f) or int(f) != v or not lo <= int(f) <= hi:
            raise ValueError(f"{name} must be a whole number from {lo} to {hi}, got {quote(v)}")
        return int(f)
    return check


def _step(v):
    f = _float(v)
    if not (math.isfinite(f) and 0.5 <= f <= 80.0):
        raise ValueError(f"step must be between 0.5 and 80 degrees, got {quote(v)}")
    return f


# the parameters that set how many vertices a primitive has
_SIZE_PARAMS = ("step", "slices", "stacks", "sides", "rings", "divisions")

# name -> (builder, {param: (default, validator)})
PRIMITIVES = {
    "course_sphere": (course_sphere, {"radius": (0.75, _pos("radius")), "step": (10.0, _step)}),
    "course_sphere_open": (course_sphere_open, {"radius": (0.75, _pos("radius")), "step": (10.0, _step)}),
    "sphere": (sphere, {"radius": (1.0, _pos("radius")), "slices": (16, _count("slices", 3)),
                        "stacks": (16, _count("stacks", 2))}),
    "cube": (cube, {"size": (1.0, _pos("size"))}),
    "cone": (cone, {"base": (1.0, _pos("base")), "height": (2.0, _pos("height")),
                    "slices": (16, _count("slices", 3)), "stacks": (8, _count("stacks", 1))}),
    "cylinder": (cylinder, {"radius": (1.0, _pos("radius")), "height": (2.0, _pos("height")),
                            "slices": (16, _count("slices", 3)), "stacks": (1, _count("stacks", 1))}),
    "torus": (torus, {"inner": (0.25, _pos("inner")), "outer": (1.0, _pos("outer")),
                      "sides": (16, _count("sides", 3)), "rings": (32, _count("rings", 3))}),
    "icosahedron": (icosahedron, {"radius": (1.0, _pos("radius"))}),
    "color_cube": (color_cube, {"size": (1.0, _pos("size"))}),
    "course_color_cube": (course_color_cube, {"dia": (0.5, _pos("dia"))}),
    "rgb_triangle": (rgb_triangle, {}),
    "plane": (plane, {"width": (10.0, _pos("width")), "depth": (10.0, _pos("depth")),
                      "divisions": (10, _count("divisions", 1))}),
}


def _vertex_count(name: str, p: dict) -> int:
    """Vertices the builder of ``name`` makes for the validated parameters ``p``."""
    if name in ("course_sphere", "course_sphere_open"):
        thetas = len(np.arange(-180.0, 180.0 + 1e-9, p["step"]))
        fans = 2 * (thetas + 1) if name == "course_sphere" else 0
        return (len(np.arange(-80.0, 80.0, p["step"])) + 1) * thetas + fans
    if name == "sphere":
        return (p["slices"] + 1) * (p["stacks"] + 1)
    if name == "cone":
        return (p["stacks"] + 1) * (p["slices"] + 1) + p["slices"] + 2
    if name == "cylinder":
        return (p["stacks"] + 1) * (p["slices"] + 1) + 2 * (p["slices"] + 2)
    if name == "torus":
        return (p["sides"] + 1) * (p["rings"] + 1)
    if name == "plane":
        return (p["divisions"] + 1) ** 2
    return 0  # fixed-size shapes


def validate_params(name: str, params: dict) -> dict:
    """Fill defaults and check every parameter; unknown names or bad values are a ValueError."""
    if name not in PRIMITIVES:
        raise ValueError(f"unknown primitive {name!r} (known: {', '.join(PRIMITIVES)})")
    spec = PRIMITIVES[name][1]
    extra = set(params) - set(spec)
    if extra:
        raise ValueError(f"{name}: unknown parameter(s) {', '.join(sorted(extra))}")
    out = {}
    for key, (default, check) in spec.items():
        try:
            out[key] = check(params.get(key, default))
        except (TypeError, ValueError, OverflowError) as exc:  # int(inf) is an OverflowError
            raise ValueError(f"{name}: {exc}") from None
    count = _vertex_count(name, out)
    if count > MAX_PRIMITIVE_VERTICES:
        knobs = " and ".join(f"{k}={out[k]:g}" for k in out if k in _SIZE_PARAMS)
        raise ValueError(f"{name}: {knobs} make {count:,} vertices, more than the limit of "
                         f"{MAX_PRIMITIVE_VERTICES:,} vertices per primitive")
    return out


_shared: weakref.WeakValueDictionary = weakref.WeakValueDictionary()


def build(name: str, **params) -> MeshData:
    """Primitive ``name`` with validated ``params``.

    Meshes are immutable, so equal requests share one ``MeshData`` (while anything holds it):
    a thousand separately created unit cubes are one mesh, uploaded once and drawn instanced."""
    p = validate_params(name, params)
    key = (name, tuple(sorted(p.items())))
    mesh = _shared.get(key)
    if mesh is None:
        mesh = PRIMITIVES[name][0](**p)
        _shared[key] = mesh
    return mesh
