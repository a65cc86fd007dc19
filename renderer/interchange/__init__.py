"""Scenes in and out: glTF 2.0 and OBJ/MTL import as editable subtrees, and export.

(The lead's package docstring, with the mapping rules, replaces this one on merge.)
"""
