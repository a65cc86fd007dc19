"""The shared mapping functions the glTF reader calls, in one place.

They live in the lead's modules (``result``, ``pbr``, ``punctual``, ``cameras``, ``texmatrix``:
see the package docstring for the mapping rules); the reader imports them only from here.
"""

from __future__ import annotations

from .cameras import camera_from_gltf
from .pbr import material_from_gltf
from .punctual import light_from_gltf
from .result import ImportCancelled, ImportedScene, ImportSummary
from .texmatrix import texture_transform_from_gltf

__all__ = ["ImportCancelled", "ImportedScene", "ImportSummary", "camera_from_gltf",
           "light_from_gltf", "material_from_gltf", "texture_transform_from_gltf"]
