"""Spatial structures and queries (the course's 2.4 to 2.6), on scene data and numpy only:

* ``visibility``: which instances are drawn at all (visible, chosen by every Switch);
* ``bvh`` / ``scenebvh``: a binned-SAH BVH inside each mesh, and a box and a sphere round
  every node's subtree, refitted when nodes move (``SceneBVH``, ``scene_bvh``);
* ``culling``: view-frustum culling through the scene BVH (``cull``, ``frustum_planes``);
* ``picking``: the nearest hit along a ray, through both BVHs (``pick``, ``ray_from_pixel``);
* ``polygons`` / ``bsp``: the scene's polygons in world space, the painter's depth sort and BSP
  trees (``build_bsp``: Build_BSP_Tree, back-to-front and front-to-back orders, the visibility
  order of objects, the nearest object along a ray).
"""

from .bsp import STRATEGIES, BSPTree, build_bsp
from .bvh import MeshBVH, mesh_bvh
from .culling import CullResult, cull, frustum_planes
from .picking import Hit, pick, pick_brute, ray_from_pixel
from .polygons import SCENE_LAYOUT, PolygonSoup, depth_sort, scene_key_of, soup_from_scene
from .scenebvh import RefitStats, SceneBVH, Volumes, scene_bvh
from .visibility import visibility

__all__ = ["Hit", "pick", "ray_from_pixel", "visibility", "BSPTree", "build_bsp", "STRATEGIES",
           "PolygonSoup", "soup_from_scene", "depth_sort", "scene_key_of", "SCENE_LAYOUT",
           "CullResult", "cull", "frustum_planes", "SceneBVH", "scene_bvh", "MeshBVH", "mesh_bvh",
           "RefitStats", "Volumes", "pick_brute"]
