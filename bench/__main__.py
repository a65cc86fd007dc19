"""``python -m bench``: every Frustum benchmark, printing numbers (no pass/fail)."""

from . import (
               animation,
               blend,
               bsp,
               csg,
               edits,
               gltf_export,
               gltf_import,
               load,
               render,
               selection,
               spatial,
               transforms,
               volume_overlay,
)

transforms.main([])
load.main([])
render.main([])
selection.main([])
edits.main([])
spatial.main([])
csg.main([])
bsp.main([])
blend.main([])
volume_overlay.main([])
animation.main([])
gltf_import.main([])
gltf_export.main([])
