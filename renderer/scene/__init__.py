"""The scene graph of the course's chapter 2: nodes, state scoping, traversal, caches, files."""

from .animation import Keyframes, Spin
from .csg import CSG, CSGError
from .fields import Field, fields_of
from .fileio import FileWriteError
from .geometry import Geometry
from .node import Group, Node, Switch
from .redisplay import Redisplay
from .scene import Scene, SceneEvent, TransformBatch
from .serialize import SceneFormatError, dumps, load_scene, loads, save_scene
from .shape import Shape
from .state import MATERIAL_PRESETS, STATE_DEFAULTS, STATE_FIELDS, Light, Material, RenderState
from .texture import Texture
from .transform import Camera, Transform
from .traversal import StackVisitor, Visitor, traverse

__all__ = [
    "CSG", "CSGError", "Field", "fields_of", "Geometry", "Group", "Node", "Switch", "Scene", "SceneEvent",
    "TransformBatch", "SceneFormatError", "FileWriteError", "dumps", "load_scene", "loads", "save_scene",
    "MATERIAL_PRESETS", "STATE_DEFAULTS", "STATE_FIELDS", "Light", "Material", "RenderState",
    "Camera", "Transform", "Texture", "StackVisitor", "Visitor", "traverse",
    "Redisplay",
    "Spin", "Keyframes",
    "Shape",
]
