# SPDX-License-Identifier: GPL-3.0-or-later
"""A result in the scene: one collection per source object holding one curve object per ridge
type, an umbilics object and optionally the isosurface. The full result stays in memory, so the
filters and the thickness redraw the curves without extracting again."""
import bmesh
import bpy
import numpy as np

from . import styles
from .result import RIDGE_TYPES, Filters, kept_umbilics, typed_polylines

SOURCE_KEY = "ridges_source"  # collection property: the source object's name
TYPE_KEY = "ridge_type"       # object property: one of RIDGE_TYPES, "umbilics" or "surface"

# Collection name -> RidgeResult, for live redraws. Not saved with the .blend file: after
# reloading, the curves stay as they were until the source is extracted again.
_results = {}


def result_of(collection):
    return _results.get(collection.name)


def source_collection(source_name):
    for c in bpy.data.collections:
        if c.get(SOURCE_KEY) == source_name:
            return c
    return None


def material(name):
    """The shared material of a ridge type (created once), coloured for every engine."""
    full = "Ridges " + name
    m = bpy.data.materials.get(full)
    if m is not None:
        return m, False
    m = bpy.data.materials.new(full)
    rgb = styles.COLOURS[name]
    m.diffuse_color = (*rgb, 1.0)  # Workbench (material colour) and the solid viewport
    m.use_nodes = True
    bsdf = m.node_tree.nodes.get("Principled BSDF")
    if bsdf is not None:
        bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
        bsdf.inputs["Roughness"].default_value = 0.45
        if name != "surface":
            # A little emission keeps the colours readable in shadow (Eevee and Cycles).
            for key in ("Emission", "Emission Color"):
                if key in bsdf.inputs:
                    bsdf.inputs[key].default_value = (*rgb, 1.0)
            if "Emission Strength" in bsdf.inputs:
                bsdf.inputs["Emission Strength"].default_value = 0.25
    return m, True


def _fill_curve(curve, points4, polylines):
    curve.splines.clear()
    for idx in polylines:
        spline = curve.splines.new("POLY")
        spline.points.add(len(idx) - 1)
        spline.points.foreach_set("co", points4[idx].ravel())


def redraw(collection, filters, thickness):
    """Refills the curves of one result collection from its stored result."""
    result = result_of(collection)
    if result is None:
        return False
    shown = typed_polylines(result, filters)
    points4 = np.hstack([result.points, np.ones((len(result.points), 1))]).astype(np.float32)
    for obj in collection.objects:
        kind = obj.get(TYPE_KEY)
        if kind in RIDGE_TYPES:
            _fill_curve(obj.data, points4, shown.get(kind, []))
            obj.data.bevel_depth = thickness * result.diagonal * styles.thickness_factor(kind)
        elif kind == "umbilics":
            _fill_umbilics(obj.data, result.umbilic_position[kept_umbilics(result, filters)])
    return True


def _fill_umbilics(mesh, positions):
    mesh.clear_geometry()
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", positions.astype(np.float32).ravel())
    mesh.update()


def result_collections():
    return [c for c in bpy.data.collections if c.get(SOURCE_KEY) is not None]


def redraw_all(filters, thickness):
    for c in result_collections():
        redraw(c, filters, thickness)


def show_umbilics(visible):
    for c in result_collections():
        for obj in c.objects:
            if obj.get(TYPE_KEY) == "umbilics":
                obj.hide_viewport = obj.hide_render = not visible


def _umbilic_marker(name, radius, created):
    mesh = _new(bpy.data.meshes, name, created)
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=2, **{_icosphere_size_key(): radius})
    bm.to_mesh(mesh)
    bm.free()
    for poly in mesh.polygons:
        poly.use_smooth = True
    return _new(bpy.data.objects, name, created, mesh)


def _icosphere_size_key():
    # Blender 3.0 renamed bmesh.ops.create_icosphere's `diameter` to `radius`.
    return "radius" if bpy.app.version >= (3, 0, 0) else "diameter"


def _remove_collection(collection):
    _results.pop(collection.name, None)
    for obj in list(collection.objects):
        data = obj.data
        bpy.data.objects.remove(obj)
        if data is not None and data.users == 0:
            if isinstance(data, bpy.types.Curve):
                bpy.data.curves.remove(data)
            elif isinstance(data, bpy.types.Mesh):
                bpy.data.meshes.remove(data)
    bpy.data.collections.remove(collection)


def remove(source_name):
    c = source_collection(source_name)
    if c is not None:
        _remove_collection(c)
        return True
    return False


def _new(pool, name, created, *args):
    """pool.new(name, ...), remembered in `created` with the name it was asked to have."""
    block = pool.new(name, *args)
    block["_ridges_name"] = name
    created.append(block)
    return block


def _delete(created):
    for block in reversed(created):
        try:
            if isinstance(block, bpy.types.Object):
                bpy.data.objects.remove(block)
            elif isinstance(block, bpy.types.Curve):
                bpy.data.curves.remove(block)
            elif isinstance(block, bpy.types.Mesh):
                bpy.data.meshes.remove(block)
            elif isinstance(block, bpy.types.Material):
                bpy.data.materials.remove(block)
            elif isinstance(block, bpy.types.Collection):
                bpy.data.collections.remove(block)
        except ReferenceError:
            pass


def build(scene, source_name, result, filters=Filters(), thickness=styles.DEFAULT_THICKNESS,
          show_umbilics=True):
    """Adds the result as a new collection in `scene`, replacing the source's previous one.
    Either everything is added or, on any error, nothing is (and the old result stays)."""
    created = []
    collection = None
    try:
        collection = _new(bpy.data.collections, "Ridges " + source_name, created)
        collection[SOURCE_KEY] = source_name
        for kind in RIDGE_TYPES:
            curve = _new(bpy.data.curves, f"{source_name} {kind}", created, "CURVE")
            curve.dimensions = "3D"
            curve.bevel_resolution = 2
            curve.use_fill_caps = True
            mat, new = material(kind)
            if new:
                created.append(mat)
            curve.materials.append(mat)
            obj = _new(bpy.data.objects, f"{source_name} {kind}", created, curve)
            obj[TYPE_KEY] = kind
            collection.objects.link(obj)

        # Umbilics: one vertex each, a small sphere instanced on every vertex.
        mesh = _new(bpy.data.meshes, f"{source_name} umbilics", created)
        umbilics = _new(bpy.data.objects, f"{source_name} umbilics", created, mesh)
        umbilics[TYPE_KEY] = "umbilics"
        umbilics.instance_type = "VERTS"
        umbilics.hide_viewport = umbilics.hide_render = not show_umbilics
        collection.objects.link(umbilics)
        marker = _umbilic_marker(f"{source_name} umbilic marker",
                                 styles.UMBILIC_RADIUS * result.diagonal, created)
        mat, new = material("umbilics")
        if new:
            created.append(mat)
        marker.data.materials.append(mat)
        marker.parent = umbilics
        collection.objects.link(marker)

        if len(result.surface_vertices):
            surf = _new(bpy.data.meshes, f"{source_name} isosurface", created)
            surf.vertices.add(len(result.surface_vertices))
            surf.vertices.foreach_set("co", result.surface_vertices.ravel())
            n = len(result.surface_triangles)
            surf.loops.add(3 * n)
            surf.loops.foreach_set("vertex_index", result.surface_triangles.ravel())
            surf.polygons.add(n)
            surf.polygons.foreach_set("loop_start", np.arange(0, 3 * n, 3, dtype=np.int32))
            surf.polygons.foreach_set("loop_total", np.full(n, 3, dtype=np.int32))
            surf.polygons.foreach_set("use_smooth", np.ones(n, dtype=bool))
            surf.update(calc_edges=True)
            surf.validate()
            mat, new = material("surface")
            if new:
                created.append(mat)
            surf.materials.append(mat)
            obj = _new(bpy.data.objects, f"{source_name} isosurface", created, surf)
            obj[TYPE_KEY] = "surface"
            collection.objects.link(obj)

        _results[collection.name] = result
        redraw(collection, filters, thickness)
    except BaseException:
        if collection is not None:
            _results.pop(collection.name, None)
        _delete(created)
        raise
    # Only now does the scene change: the old result goes, the new one comes in.
    old = [c for c in bpy.data.collections
           if c is not collection and c.get(SOURCE_KEY) == source_name]
    for c in old:
        _remove_collection(c)
    # Names the old result held (Blender gave the new blocks ".001" names) are free again.
    del _results[collection.name]
    for block in created:
        if not isinstance(block, bpy.types.Material) and block.get("_ridges_name"):
            block.name = block["_ridges_name"]
            del block["_ridges_name"]
    _results[collection.name] = result
    scene.collection.children.link(collection)
    return collection
