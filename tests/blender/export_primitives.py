"""Writes Blender's primitives as OBJ meshes, as a user would export them:
blender -b --factory-startup --python-exit-code 1 --python export_primitives.py -- OUT_DIR
uv_sphere.obj (the default UV sphere), ico_sphere.obj (subdivisions 3), cube.obj (the default
cube), cube_subsurf.obj (Subdivision Surface level 3 applied), suzanne.obj (open: 3 parts, holes at the
eyes), low_uv_sphere.obj (8 segments, 6 rings), cone.obj (the default cone), cylinder.obj (the default
cylinder), plane.obj (the default plane: one quad, open), grid.obj (a 40 x 40 grid, open), all
triangulated,
object units."""
import os
import sys

import bpy


def export(name, out):
    path = os.path.join(out, name + ".obj")
    obj = bpy.context.active_object
    for o in bpy.context.scene.objects:
        o.select_set(o == obj)
    if hasattr(bpy.ops.wm, "obj_export"):
        bpy.ops.wm.obj_export(filepath=path, export_selected_objects=True, export_triangulated_mesh=True,
                              export_materials=False, export_uv=False, export_normals=False,
                              apply_modifiers=True)
    else:
        bpy.ops.export_scene.obj(filepath=path, use_selection=True, use_triangles=True,
                                 use_materials=False, use_uvs=False, use_normals=False)
    bpy.data.objects.remove(obj)


def main():
    out = sys.argv[sys.argv.index("--") + 1]
    os.makedirs(out, exist_ok=True)
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    bpy.ops.mesh.primitive_uv_sphere_add()
    export("uv_sphere", out)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    export("ico_sphere", out)
    bpy.ops.mesh.primitive_cube_add()
    export("cube", out)
    bpy.ops.mesh.primitive_cube_add()
    mod = bpy.context.active_object.modifiers.new("subsurf", "SUBSURF")
    mod.levels = mod.render_levels = 3
    export("cube_subsurf", out)
    bpy.ops.mesh.primitive_monkey_add()
    export("suzanne", out)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=8, ring_count=6)
    export("low_uv_sphere", out)
    bpy.ops.mesh.primitive_cone_add()
    export("cone", out)
    bpy.ops.mesh.primitive_cylinder_add()
    export("cylinder", out)
    bpy.ops.mesh.primitive_plane_add()
    export("plane", out)
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=40, y_subdivisions=40, size=2)
    export("grid", out)


main()
