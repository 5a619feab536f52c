# SPDX-License-Identifier: GPL-3.0-or-later
"""A result in the scene: one collection per source object holding one object per ridge type, an
umbilics object and optionally the isosurface, all parented to the source. Each ridge object is
a mesh of edges whose points carry the result's attributes; a Geometry Nodes modifier
(node_groups) filters, lifts and tubes them, so the result and its filters live in the .blend:
saved, undone and reopened like any mesh."""
import bpy
import numpy as np

from . import node_groups, styles
from .lift import surface_lift
from .result import RIDGE_TYPES, Filters, typed_meshes

SOURCE_KEY = "ridges_source"  # collection property: the source object's name
TYPE_KEY = "ridge_type"       # object property: one of RIDGE_TYPES, "umbilics" or "surface"
DIAGONAL_KEY = "ridges_diagonal"  # collection property: the model size lengths refer to
LIFT_REACH = 0.05  # ridge points farther than this (of the model size) from a shown mesh stay

# Collection name -> RidgeResult of this session's extractions, for scripts (batch renders);
# nothing shown depends on it.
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


def _fill_points(mesh, positions, edges=None, attributes=None):
    """Vertices (and edges) with point attributes, from numpy arrays."""
    mesh.clear_geometry()
    mesh.vertices.add(len(positions))
    mesh.vertices.foreach_set("co", np.asarray(positions, np.float32).ravel())
    if edges is not None and len(edges):
        mesh.edges.add(len(edges))
        mesh.edges.foreach_set("vertices", np.asarray(edges, np.int32).ravel())
    for name, (values, kind) in (attributes or {}).items():
        attribute = mesh.attributes.new(name, kind, "POINT")
        key = "vector" if kind == "FLOAT_VECTOR" else "value"
        dtype = np.int32 if kind == "INT" else np.float32
        attribute.data.foreach_set(key, np.asarray(values, dtype).ravel())
    mesh.update()


def redraw(collection, filters, thickness):
    """Sets the filters and the thickness on one result's Geometry Nodes inputs and shows the
    ridge types asked for. Needs only what the .blend holds (it works after reopening)."""
    diagonal = collection.get(DIAGONAL_KEY)
    if diagonal is None:
        return False
    for obj in collection.objects:
        kind = obj.get(TYPE_KEY)
        if kind in RIDGE_TYPES:
            node_groups.set_inputs(
                obj, Radius=thickness * diagonal * styles.thickness_factor(kind),
                Min_Confidence=filters.min_confidence, Min_Length=filters.min_length,
                Min_Strength=filters.min_strength, Min_Sharpness=filters.min_sharpness)
            obj.hide_viewport = obj.hide_render = kind not in filters.types
        elif kind == "umbilics":
            node_groups.set_inputs(obj, Min_Confidence=filters.min_confidence)
    return True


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


def _remove_collection(collection):
    _results.pop(collection.name, None)
    for obj in list(collection.objects):
        data = obj.data
        bpy.data.objects.remove(obj)
        if data is not None and data.users == 0:
            if isinstance(data, bpy.types.Mesh):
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
            elif isinstance(block, bpy.types.Mesh):
                bpy.data.meshes.remove(block)
            elif isinstance(block, bpy.types.Material):
                bpy.data.materials.remove(block)
            elif isinstance(block, bpy.types.NodeTree):
                bpy.data.node_groups.remove(block)
            elif isinstance(block, bpy.types.Collection):
                bpy.data.collections.remove(block)
        except ReferenceError:
            pass


def _covers(result, source):
    """The world meshes that may hide the ridges: the source object's evaluated mesh and the
    isosurface."""
    covers = []
    if source is not None and source.type == "MESH":
        from .sources import matrix_rows, mesh_arrays
        vertices, triangles = mesh_arrays(source, bpy.context.evaluated_depsgraph_get())
        m = matrix_rows(source.matrix_world)
        covers.append((vertices @ m[:3, :3].T + m[:3, 3], triangles))
    if len(result.surface_vertices):
        covers.append((result.surface_vertices, result.surface_triangles))
    return covers


def build(scene, source_name, result, filters=Filters(), thickness=styles.DEFAULT_THICKNESS,
          show_umbilics=True, source=None):
    """Adds the result as a new collection in `scene`, replacing the source's previous one, its
    objects parented to `source` (the Blender object it came from, if any). Either everything
    is added or, on any error, nothing is (and the old result stays)."""
    created = []
    collection = None
    try:
        collection = _new(bpy.data.collections, "Ridges " + source_name, created)
        collection[SOURCE_KEY] = source_name
        collection[DIAGONAL_KEY] = result.diagonal
        lift, direction = surface_lift(result.points, _covers(result, source),
                                       LIFT_REACH * result.diagonal, result.offsets)
        ridges_group = node_groups.group("ridges", created)
        for kind, typed in typed_meshes(result).items():
            mesh = _new(bpy.data.meshes, f"{source_name} {kind}", created)
            attributes = dict(typed.attributes, lift=(lift[typed.index], "FLOAT"),
                              lift_direction=(direction[typed.index], "FLOAT_VECTOR"))
            _fill_points(mesh, result.points[typed.index], typed.edges, attributes)
            obj = _new(bpy.data.objects, f"{source_name} {kind}", created, mesh)
            obj[TYPE_KEY] = kind
            mat, new = material(kind)
            if new:
                created.append(mat)
            node_groups.attach(obj, ridges_group)
            node_groups.set_inputs(obj, Material=mat)
            collection.objects.link(obj)

        # Umbilics: one vertex each, a small sphere on every vertex by Geometry Nodes.
        mesh = _new(bpy.data.meshes, f"{source_name} umbilics", created)
        u = result.umbilic_position
        confidence = (np.ones(len(u)) if result.umbilic_confidence is None
                      else result.umbilic_confidence)
        _fill_points(mesh, u, attributes={"confidence": (confidence, "FLOAT"),
                                          "kind": (result.umbilic_kind, "INT"),
                                          "index": (result.umbilic_index, "FLOAT")})
        umbilics = _new(bpy.data.objects, f"{source_name} umbilics", created, mesh)
        umbilics[TYPE_KEY] = "umbilics"
        umbilics.hide_viewport = umbilics.hide_render = not show_umbilics
        mat, new = material("umbilics")
        if new:
            created.append(mat)
        node_groups.attach(umbilics, node_groups.group("umbilics", created))
        node_groups.set_inputs(umbilics, Material=mat,
                               Radius=styles.UMBILIC_RADIUS * result.diagonal)
        collection.objects.link(umbilics)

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

        if source is not None:
            # Points are in world coordinates: the inverse keeps them in place (a zero scale
            # has no inverse; inverted_safe leaves such a parent's children where they are).
            inverse = source.matrix_world.inverted_safe()
            for obj in collection.objects:
                obj.parent = source
                obj.matrix_parent_inverse = inverse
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
