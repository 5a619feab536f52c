# SPDX-License-Identifier: GPL-3.0-or-later
"""Ridges: principal-curvature ridges of meshes and volumes, as curve objects coloured by type.

This is the add-on package. It must import with relative imports only, so that it loads both as
the legacy add-on ``ridges`` (Blender 3.4) and as the extension ``bl_ext.<repo>.ridges`` (4.2+).

Layout: native_library (finding libridges.so), bindings (ctypes job API), result (numpy result,
filters, per-type meshes), styles (colours), sources (Blender object -> job), lift (how far
ridge points rise above the shown mesh), node_groups (Geometry Nodes that filter and draw),
scene_result (the result in the scene), preferences, properties, operators, ui. Nothing touches the library until an extraction starts, so the
add-on enables even when the library is missing and then says why it cannot extract.
"""

bl_info = {
    "name": "Ridges",
    "author": "Ridges developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Ridges",
    "description": "Principal-curvature ridges of meshes and volumes as curves coloured by type",
    "category": "Mesh",
}

_modules = ("preferences", "properties", "operators", "ui")


def register():
    import importlib
    for name in _modules:
        importlib.import_module("." + name, __package__).register()


def unregister():
    import importlib
    for name in reversed(_modules):
        importlib.import_module("." + name, __package__).unregister()
