# SPDX-License-Identifier: GPL-3.0-or-later
"""View3D > Sidebar > Ridges: the extraction settings, the button, and the live display
settings of the stored result."""
import bpy

from . import operators, scene_result
from .result import CLASSES


class SidebarPanel:
    """Where every panel of the add-on lives: View3D > Sidebar > Ridges."""
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Ridges"


class RIDGES_PT_extract(SidebarPanel, bpy.types.Panel):
    bl_label = "Ridges"
    bl_idname = "RIDGES_PT_extract"

    def draw(self, context):
        layout = self.layout
        s = context.scene.ridges
        obj = context.active_object
        # Labels inside the fields (no split): they stay readable at the sidebar's default width.
        col = layout.column()
        col.label(text="Ridges of:")
        col.row().prop(s, "curvatures", expand=True)
        if obj is not None and obj.type == "VOLUME":
            col.prop(s, "grid")
            row = col.row()
            row.prop(s, "use_iso", text="")
            sub = row.row()
            sub.active = s.use_iso
            sub.prop(s, "iso")
        col.prop(s, "scale")
        col.prop(s, "surface_mesh")
        for name, (progress, stage) in operators.running.items():
            layout.label(text=f"{name}: {stage} {100 * progress:.0f} % (Esc cancels)",
                         icon="SORTTIME")
        layout.operator("ridges.extract", icon="IPO_EASE_IN_OUT")
        if obj is not None and scene_result.source_collection(obj.name) is not None:
            layout.operator("ridges.remove", icon="X")


class RIDGES_PT_display(SidebarPanel, bpy.types.Panel):
    bl_label = "Display"
    bl_parent_id = "RIDGES_PT_extract"

    def draw(self, context):
        layout = self.layout
        s = context.scene.ridges
        col = layout.column()
        col.prop(s, "min_confidence")
        col.prop(s, "min_length")
        col.prop(s, "thickness")
        grid = layout.grid_flow(columns=2, even_columns=True)
        for curvature in ("max", "min"):
            box = grid.column(align=True)
            box.label(text=curvature.title())
            for kind in CLASSES:
                box.prop(s, f"show_{curvature}_{kind}", text=kind.title(), toggle=True)
        layout.prop(s, "show_umbilics")


class RIDGES_PT_advanced(SidebarPanel, bpy.types.Panel):
    bl_label = "Advanced"
    bl_parent_id = "RIDGES_PT_extract"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        s = context.scene.ridges
        col = self.layout.column()
        col.prop(s, "tolerance")
        row = col.row()
        row.prop(s, "use_flat_curvature", text="")
        sub = row.row()
        sub.active = s.use_flat_curvature
        sub.prop(s, "flat_curvature")
        col.prop(s, "resolution")
        col.prop(s, "smoothing")
        col.label(text="Threads: Preferences > Add-ons > Ridges")


def object_menu(self, context):
    """Object > Extract Ridges (so F3 search finds the operator too)."""
    self.layout.separator()
    self.layout.operator("ridges.extract", icon="IPO_EASE_IN_OUT")


classes = (RIDGES_PT_extract, RIDGES_PT_display, RIDGES_PT_advanced)
_register, _unregister = bpy.utils.register_classes_factory(classes)


def register():
    _register()
    bpy.types.VIEW3D_MT_object.append(object_menu)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(object_menu)
    _unregister()
