# SPDX-License-Identifier: GPL-3.0-or-later
"""Batch renders of ridges, for figures, turntables and batch jobs over many scans:

  blender -b --factory-startup --python-exit-code 1 --python batch.py -- INPUT --out OUT.png
  blender ... --python batch.py -- --polynomial EXPR --box XMIN XMAX YMIN YMAX ZMIN ZMAX --out ..

INPUT is any file `ridges extract` reads (mesh, VDB, NRRD, NIfTI, raw-less volumes, points).
The ridges come from the add-on's operator; the picture shows the isosurface they lie on with a
quiet material, the ridges styled like the panel, umbilics as green markers. The result JSON is
written next to the picture (OUT.json). Runs from a checkout (after the build) or from an
installed add-on's folder; when the add-on is not enabled it is loaded from this folder.
Any failure prints "ridges batch: error: ..." and exits non-zero.
"""
import argparse
import importlib.util
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


class BatchError(Exception):
    pass


def parse(argv):
    p = argparse.ArgumentParser(prog="batch.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", nargs="?", help="a mesh, volume or point file")
    p.add_argument("--polynomial", help="extract from polynomial(x, y, z) = iso instead")
    p.add_argument("--box", type=float, nargs=6, metavar="V",
                   help="the polynomial's box: xmin xmax ymin ymax zmin zmax")
    p.add_argument("--out", required=True, help="the PNG to write (turntables: OUT_0001.png ..)")
    p.add_argument("--engine", default="WORKBENCH", choices=["WORKBENCH", "EEVEE", "CYCLES"])
    p.add_argument("--width", type=int, default=1200)
    p.add_argument("--height", type=int, default=900)
    p.add_argument("--samples", type=int, default=64, help="Eevee and Cycles samples")
    p.add_argument("--view", type=float, nargs=2, metavar=("AZIMUTH", "ELEVATION"),
                   default=(35.0, 25.0), help="camera direction in degrees (default 35 25)")
    p.add_argument("--up", default="z", choices=["x", "y", "z"],
                   help="the model's up axis (meshes often use y; default z)")
    p.add_argument("--turntable", type=int, default=0, metavar="N",
                   help="render N frames around the vertical axis instead of one picture")
    # Extraction, as the panel's settings.
    p.add_argument("--iso", type=float)
    p.add_argument("--grid", default="")
    p.add_argument("--scale", type=float, default=0.0,
                   help="feature scale in model units (closed meshes, NRRD/NIfTI/raw volumes; "
                        "0: from the mesh, volumes as given)")
    p.add_argument("--resolution", type=int, default=0)
    p.add_argument("--smoothing", type=int, default=-1)
    p.add_argument("--curvatures", default="BOTH", choices=["BOTH", "MAX", "MIN"])
    # Display, as the panel's settings.
    p.add_argument("--types", default="all",
                   help="comma-separated ridge types to show (max-crest,...,min-hyperbolic)")
    p.add_argument("--min-confidence", type=float, default=0.5)
    p.add_argument("--min-length", type=float, default=0.0)
    p.add_argument("--min-strength", type=float, default=0.0)
    p.add_argument("--min-sharpness", type=float, default=0.0)
    p.add_argument("--thickness", type=float, default=None)
    p.add_argument("--no-umbilics", action="store_true")
    p.add_argument("--no-surface", action="store_true", help="ridges only")
    args = p.parse_args(argv)
    if bool(args.input) == bool(args.polynomial):
        p.error("give exactly one of INPUT or --polynomial EXPR --box ...")
    if args.polynomial and not args.box:
        p.error("--polynomial needs --box XMIN XMAX YMIN YMAX ZMIN ZMAX")
    if args.width < 16 or args.height < 16:
        p.error("--width and --height must be at least 16")
    return args


def load_addon():
    """The enabled add-on, or this folder's copy registered on the spot."""
    import bpy
    if hasattr(bpy.types, "RIDGES_OT_extract") and hasattr(bpy.types.Scene, "ridges"):
        for name in ("ridges", __package__):
            if name and name in sys.modules:
                return sys.modules[name]
    spec = importlib.util.spec_from_file_location(
        "ridges", os.path.join(HERE, "__init__.py"), submodule_search_locations=[HERE])
    module = importlib.util.module_from_spec(spec)
    sys.modules["ridges"] = module
    spec.loader.exec_module(module)
    module.register()
    return module


def configure(scene, args, result_types):
    s = scene.ridges
    s.curvatures = args.curvatures
    s.scale = args.scale
    s.resolution = args.resolution
    s.min_confidence = args.min_confidence
    s.smoothing = args.smoothing
    s.grid = args.grid
    if args.iso is not None:
        s.use_iso, s.iso = True, args.iso
    s.surface_mesh = not args.no_surface
    s.min_length, s.min_strength, s.min_sharpness = (args.min_length, args.min_strength,
                                                     args.min_sharpness)
    if args.thickness is not None:
        s.thickness = args.thickness
    s.show_umbilics = not args.no_umbilics
    wanted = result_types if args.types == "all" else args.types.split(",")
    for t in wanted:
        if t not in result_types:
            raise BatchError(f"unknown ridge type '{t}'; types are {', '.join(result_types)}")
    for t in result_types:
        setattr(s, "show_" + t.replace("-", "_"), t in wanted)


def clear_scene(bpy):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)


def bounds(objects):
    import numpy as np
    pts = []
    for o in objects:
        if o.type == "MESH" and len(o.data.vertices):
            co = np.empty(3 * len(o.data.vertices))
            o.data.vertices.foreach_get("co", co)
            pts.append(co.reshape(-1, 3))
        elif o.type == "CURVE":
            for s in o.data.splines:
                co = np.empty(4 * len(s.points))
                s.points.foreach_get("co", co)
                pts.append(co.reshape(-1, 4)[:, :3])
    if not pts:
        raise BatchError("nothing was extracted: no ridges and no surface to frame")
    pts = np.concatenate(pts)
    lo, hi = pts.min(0), pts.max(0)
    return (lo + hi) / 2, float(np.linalg.norm(hi - lo)) / 2


def stage(bpy, scene, args, collection):
    """Camera fitted to the result's bounding sphere, three lights, quiet surface material."""
    from mathutils import Matrix, Vector
    centre, radius = bounds(collection.objects)
    centre = Vector(centre)
    cam_data = bpy.data.cameras.new("Ridges camera")
    cam_data.lens = 50
    cam = bpy.data.objects.new("Ridges camera", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    # Distance at which the bounding sphere fits the narrower field of view. The sensor width
    # spans the longer side of the picture.
    aspect = args.width / args.height
    half_fov = math.atan(cam_data.sensor_width / (2 * cam_data.lens))
    half_fov = math.atan(math.tan(half_fov) * min(aspect, 1 / aspect))
    distance = 1.02 * radius / math.sin(half_fov)
    cam_data.clip_start, cam_data.clip_end = distance / 100, distance * 4

    # Azimuth and elevation are taken about the model's up axis.
    up = Vector({"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}[args.up])
    ahead = Vector({"x": (0, 0, -1), "y": (0, 0, 1), "z": (0, -1, 0)}[args.up])
    side = ahead.cross(up)

    def place(azimuth, elevation):
        a, e = math.radians(azimuth), math.radians(elevation)
        direction = (math.cos(e) * math.sin(a)) * -side + (math.cos(e) * math.cos(a)) * ahead \
            + math.sin(e) * up
        cam.location = centre + distance * direction
        forward = -direction
        right = forward.cross(up).normalized()
        cam_up = right.cross(forward)
        cam.matrix_world = Matrix((
            (right.x, cam_up.x, -forward.x, cam.location.x),
            (right.y, cam_up.y, -forward.y, cam.location.y),
            (right.z, cam_up.z, -forward.z, cam.location.z),
            (0, 0, 0, 1)))

    for name, energy, rot in (("key", 2.0, (50, 10, 30)), ("fill", 0.5, (60, -20, -120)),
                              ("rim", 0.8, (-40, 0, 180))):
        light = bpy.data.lights.new("Ridges " + name, "SUN")
        light.energy = energy
        obj = bpy.data.objects.new("Ridges " + name, light)
        obj.rotation_euler = tuple(math.radians(v) for v in rot)
        scene.collection.objects.link(obj)
    world = bpy.data.worlds.new("Ridges world")
    world.color = (0.55, 0.56, 0.58)  # Workbench background
    world.use_nodes = True
    bg = world.node_tree.nodes.get("Background")
    if bg is not None:
        bg.inputs["Color"].default_value = (0.9, 0.9, 0.92, 1)
        bg.inputs["Strength"].default_value = 0.3
    scene.world = world
    return place


def set_engine(scene, args):
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = args.width, args.height, 100
    r.image_settings.file_format = "PNG"
    r.film_transparent = False
    if args.engine == "WORKBENCH":
        r.engine = "BLENDER_WORKBENCH"
        shading = scene.display.shading
        shading.light, shading.color_type = "STUDIO", "MATERIAL"
        shading.show_cavity = False
        shading.background_type = "VIEWPORT"
        shading.background_color = (0.92, 0.92, 0.93)
        scene.display.render_aa = "8"
    elif args.engine == "EEVEE":
        r.engine = "BLENDER_EEVEE"
        scene.eevee.taa_render_samples = args.samples
        scene.eevee.use_gtao = True
    else:
        r.engine = "CYCLES"
        scene.cycles.samples = args.samples
        scene.cycles.use_denoising = False
        scene.cycles.device = "CPU"
    scene.view_settings.view_transform = "Standard"


def run(argv):
    import bpy
    args = parse(argv)
    if args.input and not os.path.isfile(args.input):
        raise BatchError(f"input not found: {args.input}")
    out = os.path.abspath(args.out)
    if not os.path.isdir(os.path.dirname(out)):
        raise BatchError(f"output folder does not exist: {os.path.dirname(out)}")
    ridges = load_addon()
    from importlib import import_module
    result_mod = import_module(ridges.__name__ + ".result")
    scene_result = import_module(ridges.__name__ + ".scene_result")
    scene = bpy.context.scene
    clear_scene(bpy)
    configure(scene, args, list(result_mod.RIDGE_TYPES))
    json_path = os.path.splitext(out)[0] + ".json"
    t0 = time.perf_counter()
    try:
        if args.polynomial:
            status = bpy.ops.ridges.extract(polynomial=args.polynomial, box=args.box,
                                            json_path=json_path)
        else:
            status = bpy.ops.ridges.extract(filepath=os.path.abspath(args.input),
                                            json_path=json_path)
    except RuntimeError as e:
        raise BatchError(str(e).strip().removeprefix("Error: ")) from None
    if status != {"FINISHED"}:
        raise BatchError("the extraction did not finish")
    extract_seconds = time.perf_counter() - t0
    name = "polynomial" if args.polynomial else os.path.basename(args.input)
    collection = scene_result.source_collection(name)
    result = scene_result.result_of(collection) if collection is not None else None
    if result is None or (result.ridge_count == 0 and len(result.umbilic_position) == 0):
        raise BatchError("nothing extracted: the surface has no ridges and no umbilics")
    surface_material = bpy.data.materials.get("Ridges surface")
    if surface_material is not None:
        surface_material.diffuse_color = (0.78, 0.78, 0.76, 1)
    place = stage(bpy, scene, args, collection)
    set_engine(scene, args)
    t1 = time.perf_counter()
    written = []
    if args.turntable > 0:
        stem, ext = os.path.splitext(out)
        for i in range(args.turntable):
            place(args.view[0] + 360.0 * i / args.turntable, args.view[1])
            scene.render.filepath = f"{stem}_{i + 1:04d}{ext or '.png'}"
            bpy.ops.render.render(write_still=True)
            written.append(scene.render.filepath)
    else:
        place(*args.view)
        scene.render.filepath = out
        bpy.ops.render.render(write_still=True)
        written.append(out)
    for path in written:
        if not os.path.isfile(path):
            raise BatchError(f"the render did not write {path}")
    print(f"ridges batch: {result.ridge_count} ridges, {len(result.umbilic_position)} umbilics; "
          f"extraction {extract_seconds:.1f} s, rendering {time.perf_counter() - t1:.1f} s; "
          f"wrote {', '.join(written)} and {json_path}", flush=True)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        run(argv)
    except BatchError as e:
        print(f"ridges batch: error: {e}", file=sys.stderr, flush=True)
        sys.exit(1)


if __name__ == "__main__":
    main()
