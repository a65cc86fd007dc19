"""Frustum's matrix math: the course's Matrix/Quat classes done with numpy.

Convention: column vectors (``p' = M @ p``), matrices stored as numpy ``(4, 4)`` float64 arrays
in row-major order (``M[row, col]``; translation in ``M[:3, 3]``).  ``renderer.gl`` transposes
once when it uploads a matrix to OpenGL, which reads column-major.  Angles are in degrees where
OpenGL uses degrees.  See ``matrix`` for the constructors, ``quat`` for quaternions and slerp,
``decompose`` for ``M = T R H S`` and Euler angles, ``stack`` for the GL matrix stack.
"""

from .decompose import ORDERS, Decomposition, compose, decompose, euler_from_matrix, euler_matrix
from .matrix import (
    as_matrix,
    cofactor_normal_matrix,
    frustum,
    identity,
    invert,
    is_invertible,
    look_at,
    normal_matrix,
    normalize,
    ortho,
    ortho2d,
    perspective,
    rotate,
    rotate_axes,
    rotate_from_to,
    rotate_x,
    rotate_y,
    rotate_z,
    scale,
    shear,
    transform_point,
    transform_points,
    transform_vector,
    transform_vectors,
    translate,
    vec3,
)
from .quat import Quat, slerp
from .stack import MODELVIEW, PROJECTION, TEXTURE, MatrixStack

__all__ = [
    "ORDERS", "Decomposition", "compose", "decompose", "euler_from_matrix", "euler_matrix",
    "as_matrix", "cofactor_normal_matrix", "frustum", "identity", "invert", "is_invertible",
    "look_at", "normal_matrix",
    "normalize", "ortho", "ortho2d", "perspective", "rotate", "rotate_axes", "rotate_from_to",
    "rotate_x", "rotate_y", "rotate_z", "scale", "shear", "transform_point", "transform_points",
    "transform_vector", "transform_vectors", "translate", "vec3", "Quat", "slerp",
    "MODELVIEW", "PROJECTION", "TEXTURE", "MatrixStack",
]
