# SPDX-License-Identifier: GPL-3.0-or-later
"""Ridges: principal-curvature ridges of meshes and volumes, as curve objects coloured by type.

This is the add-on package. It must import with relative imports only, so that it loads both as
the legacy add-on ``ridges`` (Blender 3.4) and as the extension ``bl_ext.<repo>.ridges`` (4.2+).
The operators, properties and panel arrive with the add-on issue; for now the package registers
cleanly and can locate the native library.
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

from . import native_library  # noqa: E402


def register():
    pass


def unregister():
    pass


__all__ = ["bl_info", "native_library", "register", "unregister"]
