"""Frustum's Qt widgets: viewport, camera control, scene tree, inspectors, CTM dialog.

Widgets never import ``app``; they edit the scene only through a ``SceneEditor`` (see
``editing``) that the application provides, so that every edit becomes an undo command.
"""
