# SPDX-License-Identifier: GPL-3.0-or-later
"""Edit > Preferences > Add-ons > Ridges: worker threads for every extraction, and the display
settings a scene starts with (copied into a scene at its first extraction)."""
import bpy
from bpy.props import FloatProperty, IntProperty

from . import styles


class RidgesPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__  # "ridges", or "bl_ext.<repo>.ridges" as an extension

    threads: IntProperty(name="Threads", default=0, min=0, max=1024,
                         description="Worker threads of an extraction (0: all cores)")
    min_confidence: FloatProperty(
        name="Min Confidence", default=0.5, min=0.0, max=1.0, subtype="FACTOR",
        description="A new scene's confidence filter (0 shows everything)")
    min_length: FloatProperty(name="Min Length", default=0.0, min=0.0, max=1.0, subtype="FACTOR",
                              description="A new scene's length filter, as a fraction of the "
                                          "model's size")
    thickness: FloatProperty(name="Thickness", default=styles.DEFAULT_THICKNESS, min=0.0,
                             max=0.05, precision=4, step=0.01,
                             description="A new scene's curve radius, as a fraction of the "
                                         "model's size")

    def draw(self, context):
        col = self.layout.column()
        col.use_property_split = True
        col.prop(self, "threads")
        col.label(text="New scenes start with:")
        col.prop(self, "min_confidence")
        col.prop(self, "min_length")
        col.prop(self, "thickness")


def get():
    """The add-on's preferences, or None (while the add-on is not registered as such, e.g. the
    batch renderer loading this folder directly)."""
    addon = bpy.context.preferences.addons.get(__package__)
    return addon.preferences if addon is not None else None


def threads():
    p = get()
    return p.threads if p is not None else 0


def apply_defaults(settings):
    """Copies the preferences' display defaults into a scene's settings, once per scene."""
    p = get()
    if p is None or settings.defaults_applied:
        return
    settings.defaults_applied = True
    for name in ("min_confidence", "min_length", "thickness"):
        if not settings.is_property_set(name):
            setattr(settings, name, getattr(p, name))


classes = (RidgesPreferences,)
register, unregister = bpy.utils.register_classes_factory(classes)
