# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on's settings, on the scene (scene.ridges): what to extract, and how the stored result
is shown. Display settings redraw the curves at once, without extracting again."""
import math

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from . import preferences, styles
from .result import RIDGE_TYPES, Filters


def _limits(name, integer=False, zero_is_automatic=False):
    """min/max of a numeric setting, from the library's one table (ridges_setting_range), so
    the panel refuses what the library would. None when the library cannot load: the add-on
    still enables, and Extract then says why it cannot run. Where 0 means "automatic" the
    minimum is 0 (Blender would otherwise clamp the default 0 up to the range: a resolution of
    8 knots made a blob of the camel)."""
    try:
        from . import bindings
        lo, hi, _ = bindings.setting_range(name)
    except Exception:
        return {}
    if zero_is_automatic:
        lo = min(lo, 0.0)
    cast = int if integer else float
    return {k: cast(v) for k, v in (("min", lo), ("max", hi)) if math.isfinite(v)}


def _redraw(self, context):
    from . import scene_result
    scene_result.redraw_all(self.filters(), self.thickness)


def _show_umbilics(self, context):
    from . import scene_result
    scene_result.show_umbilics(self.show_umbilics)


def _type_toggle(ridge_type):
    return BoolProperty(name=ridge_type.replace("-", " ").title(), default=True, update=_redraw,
                        description=f"Show {ridge_type} ridges")


class RidgesSettings(bpy.types.PropertyGroup):
    # -- extraction ---------------------------------------------------------------------------
    curvatures: EnumProperty(
        name="Curvatures", default="BOTH",
        items=[("BOTH", "Both", "Ridges of k1 and of k2"),
               ("MAX", "Max", "Ridges of the larger curvature k1 only"),
               ("MIN", "Min", "Ridges of the smaller curvature k2 only")])
    scale: FloatProperty(
        name="Feature Scale", default=0.0, soft_max=10.0, precision=4, subtype="DISTANCE",
        **_limits("scale", False, True),
        description="The size of the smallest feature that counts. Meshes: in the object's "
                    "units (0: chosen from the mesh, a few edges or more where the mesh is "
                    "noisy). Volumes: in the grid's units, the voxels are smoothed to it first "
                    "(0: as given)")
    resolution: IntProperty(
        name="Resolution", default=0, soft_max=1024, **_limits("resolution", True, True),
        description="Meshes: knots of the field along the longest side (0: automatic, three "
                    "per feature scale)")
    use_iso: BoolProperty(name="Isovalue", default=False,
                          description="Use this isovalue instead of the source's default")
    iso: FloatProperty(name="Isovalue", default=0.0,
                       description="Volumes: the isovalue of the surface (fog volumes default "
                                   "to half the largest value, level sets to 0)")
    grid: StringProperty(name="Grid", default="",
                         description="Volumes: the grid to use (empty: the first scalar grid)")
    tolerance: FloatProperty(name="Tolerance", default=1e-6, soft_min=1e-10, soft_max=1e-2,
                             precision=7, **_limits("tolerance"),
                             description="Residual tolerance of every ridge point, as a "
                                         "fraction of the domain diagonal")
    use_flat_curvature: BoolProperty(
        name="Flat Curvature", default=False,
        description="Set the flatness threshold instead of the source's suggestion")
    flat_curvature: FloatProperty(
        name="Flat Curvature", default=0.5, soft_max=100.0, **_limits("flat_curvature"),
        description="Parts where |k1| and |k2| are below this (in units of 1 / diagonal) count "
                    "as flat and get no ridges")
    smoothing: IntProperty(
        name="Smoothing", default=-1, **_limits("smoothing", True),
        description="Meshes: Gaussian passes on the distance field against facet creases "
                    "(-1: automatic, one pass; 0: none)")
    surface_mesh: BoolProperty(name="Isosurface", default=False,
                               description="Also add the surface the ridges lie on as a mesh")
    # -- display (live) -----------------------------------------------------------------------
    min_length: FloatProperty(
        name="Min Length", default=0.0, min=0.0, max=10.0, soft_max=0.25, precision=3,
        step=0.5, update=_redraw, subtype="FACTOR",
        description="Hide ridges shorter than this fraction of the model's size (the diagonal "
                    "of its bounding box): 0.05 keeps the ridges longer than a twentieth of it")
    # Scripts and batch renders only (their ranges depend on the model: DESIGN.md section 6).
    min_strength: FloatProperty(name="Min Strength", default=0.0, min=0.0, update=_redraw,
                                description="Hide ridges whose integral of |k| is below this")
    min_sharpness: FloatProperty(name="Min Sharpness", default=0.0, min=0.0, update=_redraw,
                                 description="Hide ridges whose sharpness (scale-free) is below "
                                             "this")
    min_confidence: FloatProperty(
        name="Min Confidence", default=0.5, min=0.0, max=1.0, update=_redraw, subtype="FACTOR",
        description="Hide ridges and umbilics that stand out of the sampling's noise less than "
                    "this: 0.5 hides what noise at the feature scale could make, 0 shows "
                    "everything (exact surfaces have confidence 1). Ridges with no point above "
                    "half of it when extracting are not traced: extract again after lowering it")
    thickness: FloatProperty(name="Thickness", default=styles.DEFAULT_THICKNESS, min=0.0,
                             max=0.05, precision=4, step=0.01, update=_redraw,
                             description="Curve radius as a fraction of the domain diagonal "
                                         "(crests are drawn thicker)")
    show_umbilics: BoolProperty(name="Umbilics", default=True, update=_show_umbilics,
                                description="Show the umbilic markers")
    # Set once the add-on preferences' display defaults were copied into this scene.
    defaults_applied: BoolProperty(default=False, options={"HIDDEN"})
    show_max_crest: _type_toggle("max-crest")
    show_max_elliptic: _type_toggle("max-elliptic")
    show_max_hyperbolic: _type_toggle("max-hyperbolic")
    show_min_crest: _type_toggle("min-crest")
    show_min_elliptic: _type_toggle("min-elliptic")
    show_min_hyperbolic: _type_toggle("min-hyperbolic")

    def filters(self):
        types = tuple(t for t in RIDGE_TYPES if getattr(self, "show_" + t.replace("-", "_")))
        return Filters(self.min_length, self.min_strength, self.min_sharpness, types,
                       self.min_confidence)

    def params(self):
        """Keyword arguments for bindings.make_params."""
        return dict(
            curvatures=self.curvatures,
            iso=self.iso if self.use_iso else None,
            scale=self.scale,
            resolution=self.resolution,
            tolerance=self.tolerance,
            flat_curvature=self.flat_curvature if self.use_flat_curvature else None,
            threads=preferences.threads(),
            smoothing=self.smoothing,
            surface_mesh=1 if self.surface_mesh else 0,
            # Everything traced is kept for the live filter; seeds below half of it start no
            # ridge, as the CLI's at --min-confidence (the CT head in Blender: 57 s -> 22.5 s).
            seed_confidence=0.5 * self.min_confidence,
        )


classes = (RidgesSettings,)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.Scene.ridges = bpy.props.PointerProperty(type=RidgesSettings)


def unregister():
    del bpy.types.Scene.ridges
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
