"""Scenes in and out: glTF 2.0, OBJ/MTL and trimesh's other formats as editable subtrees.

An imported file becomes a subtree of ordinary Frustum nodes (``ImportedScene.root``, a
``Group`` named after the file), never one flattened mesh; export writes a scene or a subtree
so that Blender, three.js or a game engine open it.  Nothing here imports GL or Qt.

How glTF maps onto Frustum's scene graph
----------------------------------------
* A glTF node is a ``Transform`` (components from TRS, or a raw matrix).  A mesh with one
  primitive is a ``Geometry``, with several a ``Group`` of them; a mesh used by several nodes
  is one node with several parents (a DAG instance, which is what glTF mesh reuse means).
* Materials: metallic-roughness to the fixed-function Blinn-Phong material by the mapping in
  ``pbr`` (documented there, both ways).  The imported factors are kept on ``Material.pbr`` and
  written back unchanged while the Blinn-Phong values are still the ones they gave.
  ``alphaMode`` and ``doubleSided`` become a ``RenderState`` (blending, alpha test, culling,
  two-sided lighting) wrapping the primitive's geometry.
* Lights (``KHR_lights_punctual``, ``punctual``): glTF lights light the whole scene, a Frustum
  ``Light`` lights the subtree of the group it sits in, so an imported light sits directly under
  the import root with its world placement in ``position`` / ``spot_direction`` (a light on or
  below a camera's node stays there, as a head-light).  Intensity, range and cone angles map to
  OpenGL's attenuation and spot exponent as ``punctual`` documents.
* Cameras (``cameras``): a ``Camera`` under its node's ``Transform``; the first is made active.
* ``KHR_texture_transform`` is the texture matrix (``texmatrix``), with glTF's top-left uv
  origin turned into OpenGL's bottom-left one.

Frustum's own files
-------------------
glTF's ``extras`` carry what glTF cannot say, so that a Frustum scene exported and imported
again has the same node kinds, names, sharing and look: each glTF node written for a Frustum
node has ``extras.frustum = {"id", "kind", "fields"}`` (only the fields its glTF part does not
already say); kinds without a glTF meaning (groups, state nodes, animators) are glTF nodes with
no mesh; a node with several parents is written once per path with the same ``id`` and made one
shared node again on import; materials carry the exact Blinn-Phong values in
``extras.frustum.material``.  A Transform whose matrix is no glTF TRS (a shear, a projective
matrix) is two glTF nodes, the inner one marked ``{"kind": "split", "of": ID}`` (``gltf_nodes``),
which Frustum's reader makes one Transform again and other tools read as two nested nodes.
These are read only from files whose ``asset.generator`` starts with "Frustum"; other tools
ignore them.
"""

from .result import ImportCancelled, ImportedScene, ImportSummary

__all__ = ["ImportedScene", "ImportSummary", "ImportCancelled"]
