"""``Geometry``: a leaf that draws a mesh, either a named primitive or an imported mesh.

A primitive is kept as its name and parameters (so the inspector can edit "radius" or "step"
and saved files stay small); its ``MeshData`` is built on first use and rebuilt when a
parameter changes.  An imported mesh keeps the file it came from (``source``) for saving.
``color`` is the current colour (``glColor``) used where the mesh has no vertex colours;
``material`` is the geometry's own material (the course's ``Primitive::getMaterial()``),
or ``None`` to use the one in scope.
"""

from __future__ import annotations

import os

from ..geometry import MeshData, build, validate_params
from ..geometry.normals import COURSE_PRIMITIVES, METHODS, shown
from .fields import Field, boolean, choice, number, rgba
from .node import Node
from .state import Material
from .texture import Texture

__all__ = ["Geometry"]


NORMALS = ("auto", "as built") + METHODS  # Geometry.normals: see renderer.geometry.normals
_NORMALS_FIELDS = ("normals", "crease_angle", "flip_normals")


class Geometry(Node):
    kind = "geometry"
    # the normals fields (normals, crease_angle, flip_normals) apply to its mesh; a CSG result
    # and a Shape (whose vertices carry their own normals) say False
    takes_normals = True
    color = Field((1.0, 1.0, 1.0, 1.0), rgba, "the current colour where there are no vertex colours")
    # the normals drawn (renderer.geometry.normals): "as built" keeps the mesh's own, the
    # methods recompute them; "auto" is the course's averaged normals (equation 1.80) for its
    # own sphere and "as built" for everything else
    normals = Field("auto", choice(*NORMALS),
                    "vertex normals: as built, or recomputed (average is the course's equation "
                    "1.80; area/angle weighted; face = flat); auto: 1.80 for the course sphere")
    crease_angle = Field(180.0, number(0.0, 180.0),
                         "degrees: faces meeting at a sharper angle keep separate normals (180: all smooth)")
    flip_normals = Field(False, boolean, "turn the surface inside out: normals negated, winding reversed")

    def __init__(self, primitive: str | None = None, name: str | None = None, *, params=None,
                 mesh: MeshData | None = None, source: str | None = None,
                 material: Material | None = None, texture: Texture | None = None, **kw):
        if (primitive is None) == (mesh is None):
            raise ValueError("Geometry needs exactly one of a primitive name or a mesh")
        self._primitive = None
        self._params: dict = {}
        self._mesh: MeshData | None = None
        self._source = _absolute(source)
        self._material: Material | None = None
        self._texture: Texture | None = None
        super().__init__(name or (primitive or getattr(mesh, "name", None) or "Mesh"), **kw)
        if primitive is not None:
            self._params = validate_params(primitive, dict(params or {}))
            self._primitive = primitive
        else:
            if not isinstance(mesh, MeshData):
                mesh = MeshData.from_trimesh(mesh, name=self.name)
            self._mesh = mesh
        if material is not None:
            self.material = material
        if texture is not None:
            self.texture = texture

    @classmethod
    def from_values(cls, node_id: str, values: dict, skip=(), *, primitive: str | None = None,
                    params=None, mesh: MeshData | None = None, source=None) -> Geometry:
        """The loader's fast path (see ``Node.from_values``): fields from ``values``, and the
        primitive with its parameters or a ready ``MeshData``."""
        if (primitive is None) == (mesh is None):
            raise ValueError("Geometry needs exactly one of a primitive name or a mesh")
        node = cls.__new__(cls)
        node._primitive, node._params, node._mesh = None, {}, None
        node._source, node._material, node._texture = _absolute(source), None, None
        node._init_bare(node_id)
        node._assign(values, skip)
        if primitive is not None:
            node._params = validate_params(primitive, dict(params or {}))
            node._primitive = primitive
        else:
            node._mesh = mesh
        return node

    # source ---------------------------------------------------------------------------------
    @property
    def primitive(self) -> str | None:
        return self._primitive

    @property
    def params(self) -> dict:
        return dict(self._params)

    @property
    def source(self) -> str | None:
        """The mesh file this mesh came from, as an absolute path (None for primitives and
        inline meshes).  Saving writes it relative to the folder of the file written."""
        return self._source

    def set_params(self, **params) -> None:
        """Change primitive parameters (validated together; nothing changes on error)."""
        if self._primitive is None:
            raise ValueError(f"Geometry '{self.name}' is an imported mesh; it has no parameters")
        new = validate_params(self._primitive, {**self._params, **params})
        if new != self._params:
            self._params = new
            self._mesh = None
            self._changed("params")

    def set_primitive(self, primitive: str, params: dict | None = None) -> None:
        new = validate_params(primitive, dict(params or {}))
        self._primitive, self._params, self._mesh, self._source = primitive, new, None, None
        self._changed("params")

    def set_mesh(self, mesh: MeshData, source: str | None = None) -> None:
        if not isinstance(mesh, MeshData):
            mesh = MeshData.from_trimesh(mesh, name=self.name)
        self._primitive, self._params, self._mesh, self._source = None, {}, mesh, _absolute(source)
        self._changed("mesh")

    @property
    def mesh(self) -> MeshData:
        """The mesh drawn: ``base_mesh`` with the normals settings applied (cached until the
        base mesh or a normals field changes: this is asked for per instance)."""
        c = self.__dict__.get("_shown_mesh")
        if c is not None and c[0] is self._mesh:
            return c[1]
        base = self.base_mesh
        method = self.normals_method
        out = base if method is None and not self.flip_normals else \
            shown(base, method, self.crease_angle, self.flip_normals)
        self.__dict__["_shown_mesh"] = (base, out)
        return out

    def _changed(self, what: str) -> None:
        if what in _NORMALS_FIELDS:
            self.__dict__.pop("_shown_mesh", None)
        super()._changed(what)

    @property
    def base_mesh(self) -> MeshData:
        """The primitive as built or the mesh as imported (what a scene file saves)."""
        if self._mesh is None:
            self._mesh = build(self._primitive, **self._params)
        return self._mesh

    @property
    def normals_method(self) -> str | None:
        """The method ``normals`` asks for (None: the mesh's own normals)."""
        m = self.normals
        if m == "auto":
            return "average" if self._primitive in COURSE_PRIMITIVES else None
        return None if m == "as built" else m

    # material -------------------------------------------------------------------------------
    @property
    def material(self) -> Material | None:
        return self._material

    @material.setter
    def material(self, m: Material | None) -> None:
        if m is not None and not isinstance(m, Material):
            raise ValueError(f"Geometry '{self.name}' material must be a Material, not {m!r}")
        if self._material is not None:
            self._material._owner = None
        self._material = m
        if m is not None:
            m._owner = self
        self._changed("material")

    @classmethod
    def uniform_field(cls, field: str) -> bool:
        """The own material's and own texture's uniform fields are uniforms here too."""
        head, _, rest = field.partition(".")
        if head == "material" and rest:
            return Material.uniform_field(rest)
        if head == "texture" and rest:
            return Texture.uniform_field(rest)
        return field == "name"

    # texture --------------------------------------------------------------------------------
    @property
    def texture(self) -> Texture | None:
        """The geometry's own texture (beats a ``Texture`` node in scope), or None."""
        return self._texture

    @texture.setter
    def texture(self, t: Texture | None) -> None:
        if t is not None and not isinstance(t, Texture):
            raise ValueError(f"Geometry '{self.name}' texture must be a Texture, not {t!r}")
        if t is not None and t._owner not in (None, self):
            raise ValueError(f"Texture {t.name!r} is already the own texture of {t._owner.name!r}")
        if self._texture is not None:
            self._texture._owner = None
        self._texture = t
        if t is not None:
            t._owner = self
        self._changed("texture")

    def get_material(self) -> Material:
        """The course's ``getMaterial()``: the own material, created on first use."""
        if self._material is None:
            self.material = Material(f"{self.name} material")
        return self._material


def _absolute(source) -> str | None:
    """External references are kept absolute in memory, so that saving anywhere re-relativises
    them correctly (a relative path would silently change meaning with the current folder)."""
    if source is None:
        return None
    return os.path.abspath(os.fspath(source))
