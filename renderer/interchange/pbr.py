"""glTF's metallic-roughness materials to the course's Blinn-Phong ``Material`` and back.

There is no exact map: a PBR material's look depends on its environment, and the fixed-function
equation has no environment, no energy conservation and no Fresnel term.  This one keeps what
a person recognises (the base colour, how shiny, the colour of the highlight) and is documented
so that the numbers can be checked.

Import (``material_from_gltf``), with ``base`` = ``baseColorFactor``, ``m`` = ``metallicFactor``,
``r`` = ``roughnessFactor`` (glTF's defaults 1, 1, 1) and ``a = r**2`` (GGX's alpha):

* ``shininess`` = ``2 / a**2 - 2``, the Blinn-Phong exponent whose lobe matches a microfacet
  lobe of roughness ``a`` (Walter et al. 2007), clamped to OpenGL's 0..128;
* ``diffuse`` = ``base.rgb * ((1 - m) + m * a)``, alpha ``base.a``: a dielectric scatters its
  base colour; a metal scatters nothing, but a rough metal's lobe is so wide that it looks
  diffuse, so the metal's share goes to diffuse in proportion to ``a``;
* ``specular`` = ``f0 * (1 - a) * (n + 8) / 8`` per channel (scaled down to a largest channel
  of 1 where it is over, keeping a metal highlight's hue), with ``f0`` =
  ``0.04 * specularColorFactor * specularFactor`` (``KHR_materials_specular``; 0.04 without it)
  for the dielectric part mixed with ``base.rgb`` by ``m``: ``(n + 8) / 8`` is the normalisation
  of a Blinn-Phong lobe of exponent ``n`` relative to Lambert's, and ``1 - a`` fades the
  highlight of a rough surface, whose lobe the diffuse term already stands for;
* ``ambient`` = ``diffuse`` (as ``glColorMaterial(GL_AMBIENT_AND_DIFFUSE)`` would), so the
  scene's global ambient tints it as OpenGL does;
* ``emission`` = ``emissiveFactor * emissiveStrength`` (``KHR_materials_emissive_strength``),
  alpha 1.

The factors read are kept, as canonical JSON, on ``Material.pbr``.

Export (``material_to_gltf``): when ``Material.pbr`` is set and the colours are still exactly
the ones it maps to, its factors are written back unchanged.  Otherwise the inverse of the map
for a dielectric (``metallicFactor`` 0): ``baseColorFactor`` = ``diffuse``, ``roughnessFactor``
from ``shininess`` by the inverse of the exponent rule, ``KHR_materials_specular``'s
``specularColorFactor`` so that importing gives ``specular`` back, ``emissiveFactor`` =
``emission`` (over 1 with ``KHR_materials_emissive_strength``).  What cannot be carried (an
ambient colour other than the diffuse one, a highlight with shininess 0, an emission alpha) is
said in the notes; Frustum's own reader takes the exact values from ``extras.frustum.material``.
"""

from __future__ import annotations

import json
import math

import numpy as np

from ..scene import Material

__all__ = ["material_from_gltf", "material_to_gltf", "blinn_phong", "shininess_from_roughness",
           "roughness_from_shininess", "imported_factors", "written_back", "SPECULAR_EXT",
           "EMISSIVE_STRENGTH_EXT"]

SPECULAR_EXT = "KHR_materials_specular"
EMISSIVE_STRENGTH_EXT = "KHR_materials_emissive_strength"
DIELECTRIC_F0 = 0.04
_FIELDS = ("ambient", "diffuse", "specular", "emission", "shininess")
_TOL = 1e-6


def shininess_from_roughness(roughness: float) -> float:
    """OpenGL's specular exponent (0..128) for a glTF ``roughnessFactor``."""
    a = max(float(roughness), 0.0) ** 2
    if a <= 0.0:
        return 128.0
    return float(min(max(2.0 / (a * a) - 2.0, 0.0), 128.0))


def roughness_from_shininess(shininess: float) -> float:
    """The inverse of ``shininess_from_roughness`` (exact below 128; 128 gives the roughness
    at which the exponent reaches 128)."""
    a = math.sqrt(2.0 / (max(float(shininess), 0.0) + 2.0))
    return math.sqrt(a)


def _factors(mat: dict) -> dict:
    """The factors of a glTF material dict that the map reads, with glTF's defaults."""
    pmr = mat.get("pbrMetallicRoughness") or {}
    ext = mat.get("extensions") or {}
    spec = ext.get(SPECULAR_EXT)
    out = {
        "baseColorFactor": [float(v) for v in pmr.get("baseColorFactor", (1.0, 1.0, 1.0, 1.0))],
        "metallicFactor": float(pmr.get("metallicFactor", 1.0)),
        "roughnessFactor": float(pmr.get("roughnessFactor", 1.0)),
        "emissiveFactor": [float(v) for v in mat.get("emissiveFactor", (0.0, 0.0, 0.0))],
    }
    if spec is not None:
        out[SPECULAR_EXT] = {
            "specularFactor": float(spec.get("specularFactor", 1.0)),
            "specularColorFactor": [float(v) for v in spec.get("specularColorFactor", (1.0, 1.0, 1.0))],
        }
    strength = (ext.get(EMISSIVE_STRENGTH_EXT) or {}).get("emissiveStrength")
    if strength is not None:
        out[EMISSIVE_STRENGTH_EXT] = {"emissiveStrength": float(strength)}
    return out


def _check(f: dict, where: str) -> None:
    base = f["baseColorFactor"]
    if len(base) != 4 or len(f["emissiveFactor"]) != 3:
        raise ValueError(f"{where}: baseColorFactor needs 4 numbers and emissiveFactor 3")
    values = base + f["emissiveFactor"] + [f["metallicFactor"], f["roughnessFactor"]]
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"{where}: a factor is not a finite number")


def blinn_phong(factors: dict) -> dict:
    """The ``Material`` field values the map gives for ``factors`` (as ``_factors`` returns)."""
    base = np.clip(np.array(factors["baseColorFactor"], dtype=np.float64), 0.0, 1.0)
    m = min(max(factors["metallicFactor"], 0.0), 1.0)
    r = min(max(factors["roughnessFactor"], 0.0), 1.0)
    a = r * r
    n = shininess_from_roughness(r)
    spec = factors.get(SPECULAR_EXT)
    if spec is not None:
        f0_d = DIELECTRIC_F0 * np.array(spec["specularColorFactor"]) * spec["specularFactor"]
        f0_d = np.clip(f0_d, 0.0, 1.0)
    else:
        f0_d = np.full(3, DIELECTRIC_F0)
    f0 = f0_d * (1.0 - m) + base[:3] * m
    specular = np.clip(f0 * (1.0 - a) * (n + 8.0) / 8.0, 0.0, None)
    peak = float(specular.max())
    if peak > 1.0:  # (scaled, not clipped: a red metal's highlight stays red)
        specular = specular / peak
    diffuse = base[:3] * ((1.0 - m) + m * a)
    strength = (factors.get(EMISSIVE_STRENGTH_EXT) or {}).get("emissiveStrength", 1.0)
    emission = np.array(factors["emissiveFactor"], dtype=np.float64) * strength

    def rgba(rgb, alpha=1.0):
        return tuple(float(v) for v in rgb) + (float(alpha),)

    return {"ambient": rgba(diffuse, base[3]), "diffuse": rgba(diffuse, base[3]),
            "specular": rgba(specular), "emission": rgba(emission), "shininess": n}


def material_from_gltf(mat: dict, name: str, *, where: str = "material") -> Material:
    """A ``Material`` for the glTF material dict ``mat`` (its JSON object), by the map above;
    ``Material.pbr`` keeps the factors.  Raises ``ValueError`` naming ``where`` for factors that
    are not numbers."""
    try:
        f = _factors(mat)
    except (TypeError, ValueError, AttributeError):
        raise ValueError(f"{where}: its factors must be numbers") from None
    _check(f, where)
    values = blinn_phong(f)
    return Material(name, pbr=json.dumps(f, sort_keys=True, separators=(",", ":")), **values)


def _unchanged(material: Material, factors: dict) -> bool:
    """True when the material's colours are still those ``factors`` map to."""
    want = blinn_phong(factors)
    for k in _FIELDS:
        if not np.allclose(np.atleast_1d(getattr(material, k)), np.atleast_1d(want[k]), atol=_TOL, rtol=0):
            return False
    return True


def _stored(material: Material) -> dict | None:
    if not material.pbr:
        return None
    try:
        f = json.loads(material.pbr)
        _check(f, "pbr")
    except (ValueError, TypeError, KeyError):
        return None
    return f


def imported_factors(material: Material) -> dict | None:
    """The glTF factors ``material`` was imported from (``Material.pbr``), or None."""
    return _stored(material)


def written_back(material: Material) -> bool:
    """True when export writes the imported factors back unchanged (the colours are still the
    ones they map to)."""
    f = _stored(material)
    return f is not None and _unchanged(material, f)


def _gltf_dict(f: dict) -> dict:
    out = {"pbrMetallicRoughness": {"baseColorFactor": list(f["baseColorFactor"]),
                                    "metallicFactor": f["metallicFactor"],
                                    "roughnessFactor": f["roughnessFactor"]}}
    if any(f["emissiveFactor"]):
        out["emissiveFactor"] = list(f["emissiveFactor"])
    ext = {k: f[k] for k in (SPECULAR_EXT, EMISSIVE_STRENGTH_EXT) if k in f}
    if ext:
        out["extensions"] = ext
    return out


def material_to_gltf(material: Material) -> tuple[dict, list[str]]:
    """The glTF material dict (``pbrMetallicRoughness`` factors, ``emissiveFactor``, extensions
    and ``extras.frustum.material``, the exact colours; no textures, ``alphaMode`` or
    ``doubleSided``: the writer adds those) and one-line notes on what glTF cannot carry."""
    exact = {"material": {k: (list(getattr(material, k)) if k != "shininess" else material.shininess)
                          for k in _FIELDS}}
    stored = _stored(material)
    if stored is not None and _unchanged(material, stored):
        out = _gltf_dict(stored)
        out["extras"] = {"frustum": exact}
        return out, []
    notes = []
    d, s, e = (np.array(getattr(material, k), dtype=np.float64) for k in ("diffuse", "specular", "emission"))
    n = float(material.shininess)
    r = roughness_from_shininess(n)
    a = r * r
    f = {"baseColorFactor": [float(v) for v in np.clip(d, 0.0, 1.0)], "metallicFactor": 0.0,
         "roughnessFactor": r, "emissiveFactor": [0.0, 0.0, 0.0]}
    # the specular colour import gives back: f0 * (1 - a) * (n + 8) / 8 with f0 = 0.04 * colour
    gain = DIELECTRIC_F0 * (1.0 - a) * (n + 8.0) / 8.0
    if np.any(s[:3] > 0):
        if gain <= 0.0:
            notes.append(f"material {material.name!r}: a highlight with shininess 0 has no glTF "
                         "equivalent (written without it)")
        else:
            f[SPECULAR_EXT] = {"specularFactor": 1.0,
                               "specularColorFactor": [float(v) for v in np.clip(s[:3], 0.0, 1.0) / gain]}
    else:
        f[SPECULAR_EXT] = {"specularFactor": 0.0, "specularColorFactor": [1.0, 1.0, 1.0]}
    e = np.clip(e[:3], 0.0, None)
    peak = float(e.max())
    if peak > 1.0:
        f["emissiveFactor"] = [float(v) for v in e / peak]
        f[EMISSIVE_STRENGTH_EXT] = {"emissiveStrength": peak}
    else:
        f["emissiveFactor"] = [float(v) for v in e]
    if not np.allclose(material.ambient[:3], material.diffuse[:3], atol=1e-3):
        notes.append(f"material {material.name!r}: glTF has no ambient colour (its ambient "
                     "reflectance is taken as the diffuse one)")
    out = _gltf_dict(f)
    out["extras"] = {"frustum": exact}
    return out, notes
