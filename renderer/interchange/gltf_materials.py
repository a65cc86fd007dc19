"""glTF materials, textures and samplers to ``Material``, ``Texture`` and ``RenderState``.

* A glTF material becomes a ``Material`` through ``pbr.material_from_gltf`` (the documented
  metallic-roughness to Blinn-Phong approximation, with the original factors kept on the
  node); in a file Frustum wrote, the material's ``extras.frustum.material`` (the Material's
  exact fields) is used instead.  Each Geometry gets its own copy (a Geometry's own material
  belongs to it alone).
* Its ``baseColorTexture`` becomes a ``Texture``: the image a file beside the glTF (its absolute
  path) or bytes inside it (``<file>#image<N>``, ``embed`` on, as the single-mesh import names
  them); the sampler's wrap and filters (glTF's defaults when there is none: repeat, linear /
  linear_mipmap_linear); ``KHR_texture_transform`` to the texture matrix
  (``texmatrix.texture_transform_from_gltf``, matrix mode).  The image is decoded once, here;
  each Geometry gets a copy sharing its bytes.  An image that is missing or cannot be decoded
  is a warning: the primitive imports untextured.
* ``alphaMode``, ``alphaCutoff`` and ``doubleSided`` are drawing state: ``state_key`` gives
  the combination and ``render_state`` the ``RenderState`` that wraps the primitive's Geometry
  (BLEND: blend on, src_alpha / one_minus_src_alpha, depth writes off; MASK: alpha test
  ``gequal`` the cutoff; single-sided: cull back faces; double-sided: two-sided lighting, no
  culling; ``KHR_materials_unlit``: lighting off, the base colour as the Geometry's current
  colour; ``COLOR_0``: ``color_material`` on, so the vertex colours are drawn).

Reported as approximations (``approximated``): the PBR shading itself, the normal, occlusion,
metallic-roughness and emissive textures (not drawn, left out), vertex colours replacing the
base colour rather than multiplying it, and material extensions Frustum does not draw.
"""

from __future__ import annotations

import urllib.parse

import numpy as np

from ..scene.copy import copy_texture
from ..scene.fields import fields_of
from ..scene.node import new_id
from ..scene.state import Material, RenderState
from ..scene.texture import Texture
from .gltf_lead import material_from_gltf, texture_transform_from_gltf
from .gltf_source import GltfSource

__all__ = ["Materials", "plain", "state_key", "render_state"]

WRAPS = {10497: "repeat", 33071: "clamp_to_edge", 33648: "mirrored_repeat"}
MAG = {9728: "nearest", 9729: "linear"}
MIN = {9728: "nearest", 9729: "linear", 9984: "nearest_mipmap_nearest",
       9985: "linear_mipmap_nearest", 9986: "nearest_mipmap_linear", 9987: "linear_mipmap_linear"}
_OTHER_TEXTURES = ("normalTexture", "occlusionTexture", "emissiveTexture")
UNLIT = "KHR_materials_unlit"
_DRAWN_EXTENSIONS = {UNLIT, "KHR_texture_transform", "KHR_materials_specular",
                     "KHR_materials_emissive_strength"}


def plain(obj):
    """The JSON object a pygltflib object was read from (``gltf_model.json_of``), or, for one
    made otherwise, its ``to_dict()`` without the unset (None) and empty (``{}``) members."""
    raw = getattr(obj, "__dict__", {}).get("_json")
    if raw is not None:
        return raw
    if hasattr(obj, "to_dict"):
        obj = obj.to_dict()
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items() if v is not None and v != {}}
    if isinstance(obj, list):
        return [plain(v) for v in obj]
    return obj


def frustum_extras(extras) -> dict:
    """``extras.frustum`` as a dict (empty when absent or not an object)."""
    if isinstance(extras, dict) and isinstance(extras.get("frustum"), dict):
        return extras["frustum"]
    return {}


def state_key(mat: dict | None, *, faces: bool = True, colors: bool = False) -> tuple | None:
    """``(alphaMode, cutoff, doubleSided, unlit, vertex colours)`` of a material dict (glTF's
    defaults for None); None when the default state draws it as glTF does.  ``faces`` False (a
    point or line primitive): no culling or two-sided lighting.  ``colors``: the primitive has
    ``COLOR_0``."""
    mat = mat or {}
    mode = mat.get("alphaMode", "OPAQUE")
    if mode not in ("OPAQUE", "MASK", "BLEND"):
        raise ValueError(f"alphaMode {mode!r} is not OPAQUE, MASK or BLEND")
    cutoff = mat.get("alphaCutoff")
    cutoff = 0.5 if cutoff is None else cutoff
    if not isinstance(cutoff, int | float) or isinstance(cutoff, bool) or not 0 <= cutoff:
        raise ValueError(f"alphaCutoff {cutoff!r} is not a number >= 0")
    double = mat.get("doubleSided", False)
    if not isinstance(double, bool):
        raise ValueError(f"doubleSided {double!r} is not true or false")
    unlit = UNLIT in (mat.get("extensions") or {})
    key = (mode, float(cutoff) if mode == "MASK" else None, double if faces else None, unlit,
           colors and not unlit)
    return None if key == ("OPAQUE", None, None, False, False) else key


def render_state(key: tuple, mirrored: bool = False) -> RenderState:
    """The ``RenderState`` for a ``state_key`` combination (``mirrored``: under a transform
    with a negative determinant, where glTF's front faces are the clockwise ones)."""
    mode, cutoff, double, unlit, colors = key
    kw, words = {}, []
    if mode == "BLEND":
        kw.update(blend=True, blend_src="src_alpha", blend_dst="one_minus_src_alpha",
                  depth_write=False)
        words.append("alpha blend")
    elif mode == "MASK":
        kw.update(alpha_test="gequal", alpha_ref=min(max(cutoff, 0.0), 1.0))
        words.append(f"alpha mask {cutoff:g}")
    if double is True:
        kw.update(two_sided=True, cull="none")
        words.append("double-sided")
    elif double is False:
        kw.update(cull="front" if mirrored else "back")
        words.append("cull front (mirrored)" if mirrored else "cull back")
    if unlit:
        kw.update(lighting=False)
        words.append("unlit")
    if colors:
        kw.update(color_material=True)
        words.append("vertex colours")
    return RenderState(", ".join(words), **kw)


class Materials:
    """Materials and textures of one glTF, each made once and copied per Geometry."""

    def __init__(self, src: GltfSource, frustum: bool):
        self.src = src
        self.frustum = frustum
        self._made: dict[int, tuple] = {}
        self._textures: dict[tuple, Texture | None] = {}
        self.warnings: list[str] = []
        self.approximated: list[str] = []
        self.count = 0  # glTF materials used

    def _note(self, text: str) -> None:
        if text not in self.approximated:
            self.approximated.append(text)

    def prefetch(self) -> None:
        """Read the bytes of every image a base colour texture names (file reads: before any
        node is made, on the decoding thread)."""
        gltf = self.src.gltf
        for mat in gltf.materials or []:
            info = (plain(mat).get("pbrMetallicRoughness") or {}).get("baseColorTexture")
            t = info.get("index") if isinstance(info, dict) else None
            if isinstance(t, int) and not isinstance(t, bool) and 0 <= t < len(gltf.textures):
                image = gltf.textures[t].source
                if isinstance(image, int) and 0 <= image < len(gltf.images or []):
                    self.src.image_bytes(image)

    def uv_set(self, i) -> int:
        """The texture coordinate set the base colour texture of ``materials[i]`` uses."""
        mats = self.src.gltf.materials or []
        if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < len(mats):
            return 0  # (an index out of range is refused when the material is made)
        info = (plain(mats[i]).get("pbrMetallicRoughness") or {}).get("baseColorTexture")
        n = info.get("texCoord", 0) if isinstance(info, dict) else 0
        return n if isinstance(n, int) and not isinstance(n, bool) and 0 <= n < 8 else 0

    def material_dict(self, i: int | None) -> dict | None:
        return None if i is None else plain(self.src.gltf.materials[i])

    def for_primitive(self, i: int | None, where: str) -> tuple[Material | None, Texture | None]:
        """Copies of the Material and Texture of ``materials[i]`` for one Geometry (None for a
        primitive without a material: glTF's default material is Frustum's default look)."""
        if i is None:
            return None, None
        self.src.index(i, "materials", f"{where}.material")
        got = self._made.get(i)
        if got is None:
            got = self._make(i)
            self._made[i] = got
            self.count += 1
        mat, tex = got
        m = Material.from_values(new_id(), {k: getattr(mat, k) for k in fields_of(Material)})
        return m, (copy_texture(tex) if tex is not None else None)

    # ---------------------------------------------------------------------------------------
    def _make(self, i: int):
        gm = self.src.gltf.materials[i]
        d = plain(gm)
        name = gm.name or f"material {i}"
        exact = frustum_extras(gm.extras).get("material") if self.frustum else None
        if isinstance(exact, dict):
            try:
                mat = Material.from_values(new_id(), {"name": name, **exact}, skip=("id", "kind"))
            except ValueError as exc:
                self.src.fail(f"materials[{i}].extras.frustum.material", str(exc))
        else:
            try:
                mat = material_from_gltf(d, name, where=f"materials[{i}]")
            except ValueError as exc:
                raise ValueError(f"{self.src.name}: {exc}") from None
            self._note("metallic-roughness materials shown as Blinn-Phong (the Material panel "
                       "shows their glTF values; export writes them back while unedited)")
        pbr = d.get("pbrMetallicRoughness") or {}
        for key in _OTHER_TEXTURES:
            if key in d:
                self._note(f"{key} not drawn (left out)")
        if "metallicRoughnessTexture" in pbr:
            self._note("metallicRoughnessTexture not drawn (left out)")
        for ext in d.get("extensions") or {}:
            if ext not in _DRAWN_EXTENSIONS:
                self._note(f"material extension {ext} not drawn")
        info = pbr.get("baseColorTexture")
        tex = self._texture(info, f"materials[{i}].pbrMetallicRoughness.baseColorTexture",
                            name) if isinstance(info, dict) else None
        return mat, tex

    def _texture(self, info: dict, where: str, material_name: str) -> Texture | None:
        src = self.src
        t = src.index(info.get("index"), "textures", f"{where}.index")
        ext = (info.get("extensions") or {}).get("KHR_texture_transform")
        key = (t, repr(ext))
        if key in self._textures:
            return self._textures[key]
        gt = src.gltf.textures[t]
        tex = Texture(f"{material_name} texture")
        if self.set_image(tex, t):
            self._sampler(tex, gt.sampler, t)
            if isinstance(ext, dict):
                self._transform(tex, ext, where)
        else:
            tex = None
        self._textures[key] = tex
        return tex

    def set_image(self, tex: Texture, t: int, *, rename: bool = True) -> bool:
        """Give ``tex`` the image of ``textures[t]`` (and, with ``rename``, that image's name if
        it has one): True, or False with a warning when the image is missing or cannot be
        decoded."""
        src = self.src
        gt = src.gltf.textures[t]
        image = src.index(gt.source, "images", f"textures[{t}].source", optional=True)
        if image is None:
            self.warnings.append(f"{src.name}: textures[{t}]: has no image (extensions such as "
                                 f"KHR_texture_basisu are not read); drawn untextured")
            return False
        data, reason, embedded = src.image_bytes(image)
        if data is not None:
            ref = f"{src.here}#image{image}" if embedded else \
                str(src.folder / urllib.parse.unquote(src.gltf.images[image].uri))
            try:
                tex.set_image(ref, data)
            except ValueError as exc:
                reason = f"{src.name}: images[{image}]: {' '.join(str(exc).split())}"
            else:
                tex.embed = embedded
                named = src.gltf.images[image].name or gt.name
                if named and rename:
                    tex.name = named
                return True
        self.warnings.append(f"{reason}; drawn untextured")
        return False

    def _sampler(self, tex: Texture, s, t: int) -> None:
        src = self.src
        s = src.index(s, "samplers", f"textures[{t}].sampler", optional=True)
        kw = {"mag_filter": "linear", "min_filter": "linear_mipmap_linear"}
        if s is not None:
            gs = src.gltf.samplers[s]
            where = f"samplers[{s}]"
            for attr, table, field in (("wrapS", WRAPS, "wrap_s"), ("wrapT", WRAPS, "wrap_t"),
                                       ("magFilter", MAG, "mag_filter"),
                                       ("minFilter", MIN, "min_filter")):
                v = getattr(gs, attr)
                if v is None:
                    continue
                if v not in table:
                    src.fail(f"{where}.{attr}", f"{v!r} is not a glTF {attr} value")
                kw[field] = table[v]
        tex.set_fields(**kw)

    def _transform(self, tex: Texture, ext: dict, where: str) -> None:
        if ext.get("texCoord") not in (None, 0):
            self._note("KHR_texture_transform texCoord override ignored")
        w = f"{where}.extensions.KHR_texture_transform"
        try:
            m = np.asarray(texture_transform_from_gltf(ext, where=w), dtype=np.float64)
            tex.set_fields(matrix_mode="matrix", matrix=tuple(m.reshape(-1).tolist()))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{self.src.name}: {' '.join(str(exc).split())}") from None
