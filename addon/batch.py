# SPDX-License-Identifier: GPL-3.0-or-later
"""Batch renders of ridges, for figures, turntables and batch jobs over many scans:

  blender -b --factory-startup --python-exit-code 1 --python batch.py -- INPUT --out OUT.png
  blender ... --python batch.py -- --polynomial EXPR --box XMIN XMAX YMIN YMAX ZMIN ZMAX --out ..

INPUT is any file `ridges extract` reads (mesh, VDB, NRRD, NIfTI, raw-less volumes, points).
The ridges come from the add-on's operator; the picture shows the isosurface they lie on with a
quiet grey material, the ridges styled like the panel, umbilics as green markers. The result
JSON is written next to the picture (OUT.json). Runs from a checkout (after the build) or from
an installed add-on's folder; when the add-on is not enabled it is loaded from this folder.
Any failure prints "ridges batch: error: ..." and exits non-zero; a surface without ridges (a
sphere) is rendered, and the summary says why it has none.

Framing: the camera looks from --view at the largest connected part of the isosurface (by area;
stray bits and the ridges on them are drawn but do not widen the framing), and the lens shift
and distance are chosen so that this part's projection spans --fill of the frame.

Up (--up auto): volumes and polynomials are z-up (NIfTI's RAS and NRRD's patient spaces put
superior on +z; Blender's VDBs are z-up); STL files are z-up (3D printing's convention), OBJ
files y-up (Blender's, Maya's and Houdini's exports; Max Planck and the armadillo are too). Other
meshes and point clouds (.ply .off .xyz) have no convention: the axis of the longest side
of the largest part's bounding box is up, since statues, busts and standing figures are taller
than wide; sides within 10 % of the longest tie and y wins a tie, since such files are mostly
y-up (this stands the moai, Max Planck, the armadillo, the bunny and the camel, whose body is
as long as it is tall; its area-weighted longest principal axis lies along the body, which is
why the principal axes are not used). Limits: the sign is not guessed (+axis is up); flat
things (plates, reliefs) stand on edge, long lying things (a dachshund, a tool) stand on end,
and a z-up mesh with a y side near its longest gets y: give --up x|y|z for them.

Exposure: Workbench uses its studio light; Eevee and Cycles three sun lights fixed to the
camera and a dim world, Standard view transform, so the grey surface renders at about half
white in every engine (measured by tests/blender/test_batch_engines.py) and the ridges keep the
panel's colours.
"""
import argparse
import importlib.util
import math
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))

VOLUME_SUFFIXES = (".vdb", ".nrrd", ".nhdr", ".nii", ".nii.gz", ".raw", ".rbs")
# Linear RGB: what the camera sees behind the model, and the dim world that lights it.
BACKDROP = (0.82, 0.82, 0.84)
AMBIENT = (0.05, 0.05, 0.053)
# Sun lights in camera space: (name, strength, direction the light travels).
LIGHTS = (("key", 0.85, (0.55, -0.55, -1.0)), ("fill", 0.12, (-1.0, -0.2, -0.6)),
          ("rim", 0.35, (0.2, -0.6, 1.0)))
SURFACE_GREY = (0.78, 0.78, 0.76, 1)


class BatchError(Exception):
    pass


def parse(argv):
    p = argparse.ArgumentParser(prog="batch.py", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n\n".join(__doc__.split("\n\n")[2:]))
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
    p.add_argument("--up", default="auto", choices=["auto", "x", "y", "z"],
                   help="the model's up axis (default auto: see below)")
    p.add_argument("--fill", type=float, default=0.9,
                   help="fraction of the frame the model's largest part spans (default 0.9)")
    p.add_argument("--transparent", action="store_true",
                   help="transparent background (PNG with alpha)")
    p.add_argument("--legend", action="store_true",
                   help="a colour key of the ridge types shown, in the emptiest corner")
    p.add_argument("--turntable", type=int, default=0, metavar="N",
                   help="render N frames around the vertical axis instead of one picture")
    # Extraction, as the panel's settings.
    p.add_argument("--iso", type=float)
    p.add_argument("--grid", default="")
    p.add_argument("--scale", type=float, default=0.0,
                   help="feature scale in model units (closed meshes, volumes; "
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
    if not 0.1 <= args.fill <= 1.0:
        p.error("--fill must be between 0.1 and 1")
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
    # The surface is always extracted: the camera is framed on it (hidden with --no-surface).
    s.surface_mesh = True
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


# --- What to frame ----------------------------------------------------------------------------

def vertex_components(triangles, n_vertices):
    """Component label of every vertex (connected through triangle edges): union-find,
    vectorised over all edges at once: hook the larger root of each edge onto the smaller,
    then jump pointers until every vertex points at its root; repeat until no edge joins two
    roots."""
    import numpy as np
    parent = np.arange(n_vertices)
    a = np.concatenate([triangles[:, 0], triangles[:, 1], triangles[:, 2]])
    b = np.concatenate([triangles[:, 1], triangles[:, 2], triangles[:, 0]])
    while True:
        ra, rb = parent[a], parent[b]
        differ = ra != rb
        if not differ.any():
            return parent
        lo, hi = np.minimum(ra[differ], rb[differ]), np.maximum(ra[differ], rb[differ])
        parent[hi] = lo  # roots only, and always onto a smaller label: no cycles
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand


def largest_part(vertices, triangles):
    """The vertices of the connected part of the surface with the largest area."""
    import numpy as np
    label = vertex_components(triangles, len(vertices))
    tri_label = label[triangles[:, 0]]
    p = vertices[triangles]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    roots, inverse = np.unique(tri_label, return_inverse=True)
    biggest = roots[np.argmax(np.bincount(inverse, weights=area))]
    return vertices[label == biggest]


def framed_points(result):
    """(points to frame on, whether they are the surface's): the vertices of the largest part
    of the isosurface, or every ridge point and umbilic when there is no surface."""
    import numpy as np
    v, t = result.surface_vertices, result.surface_triangles
    if len(v) and len(t):
        return largest_part(np.asarray(v, np.float64), np.asarray(t, np.int64)), True
    pts = [np.asarray(result.points, np.float64).reshape(-1, 3),
           np.asarray(result.umbilic_position, np.float64).reshape(-1, 3)]
    pts = np.concatenate(pts)
    if len(pts) == 0:
        raise BatchError("nothing was extracted: no ridges and no surface to frame")
    return pts, False


def longest_side_up(points):
    """The axis of the longest side of the points' bounding box; sides within 10 % of it tie,
    and y wins a tie (meshes without a convention are mostly y-up: the Stanford and CGAL
    scans, Blender's OBJ and PLY exports)."""
    import numpy as np
    sides = points.max(0) - points.min(0)
    tied = sides >= 0.9 * sides.max()
    return "y" if tied[1] else "xyz"[int(np.argmax(sides))]


def up_axis(args, points):
    """--up, or by the rule in the module's docstring."""
    if args.up != "auto":
        return args.up, "given"
    if args.polynomial:
        return "z", "polynomial"
    name = args.input.lower()
    if name.endswith(VOLUME_SUFFIXES):
        return "z", "volume"
    if name.endswith(".stl"):
        return "z", "STL"
    if name.endswith(".obj"):
        return "y", "OBJ"
    return longest_side_up(points), "longest side"


# --- Camera ----------------------------------------------------------------------------------

def view_basis(up_name, azimuth, elevation):
    """(direction from the model to the camera, camera right, camera up) as numpy vectors;
    azimuth and elevation are taken about the model's up axis."""
    import numpy as np
    up = np.eye(3)["xyz".index(up_name)]
    ahead = np.array({"x": (0, 0, -1), "y": (0, 0, 1), "z": (0, -1, 0)}[up_name], float)
    side = np.cross(ahead, up)
    a, e = math.radians(azimuth), math.radians(elevation)
    direction = (math.cos(e) * math.sin(a)) * -side + (math.cos(e) * math.cos(a)) * ahead \
        + math.sin(e) * up
    right = np.cross(-direction, up)
    if np.linalg.norm(right) < 1e-9:  # looking straight along up: any right will do
        right = side
    right /= np.linalg.norm(right)
    return direction, right, np.cross(right, -direction)


def half_tangents(cam_data, width, height):
    """tan of the half field of view across and up the frame (the sensor spans the longer
    side, Blender's AUTO sensor fit)."""
    t = cam_data.sensor_width / (2 * cam_data.lens)
    return (t, t * height / width) if width >= height else (t * width / height, t)


def projected_box(points, centre, basis, distance):
    """(min, max) of the points' image-plane coordinates (x / depth, y / depth) and their
    smallest depth, for a camera at centre + distance * direction."""
    import numpy as np
    direction, right, up = basis
    d = points - centre
    depth = distance - d @ direction
    xy = np.stack([d @ right, d @ up], axis=1) / np.maximum(depth, 1e-12)[:, None]
    return xy.min(0), xy.max(0), float(depth.min())


def fit_view(points, basis, tangents, fill):
    """(centre, distance): the camera distance from the points' bounding box centre at which
    their projection spans `fill` of the frame once the lens shift centres it (so the view
    direction stays as asked)."""
    import numpy as np
    lo, hi = points.min(0), points.max(0)
    centre = (lo + hi) / 2
    radius = max(float(np.linalg.norm(hi - lo)) / 2, 1e-9)
    half = np.array(tangents)
    distance = radius / math.sin(math.atan(half.min())) * 1.02  # the bounding sphere fits
    for _ in range(30):
        bmin, bmax, near = projected_box(points, centre, basis, distance)
        ratio = float(np.max((bmax - bmin) / 2 / (fill * half)))
        # The projection shrinks about as 1 / distance; never closer than just before the
        # nearest point.
        new = max(distance * ratio, distance - near + 0.02 * radius)
        if abs(new - distance) < 1e-4 * distance:
            break
        distance = new
    return centre, distance


def point_camera(cam, centre, distance, basis, shift):
    from mathutils import Matrix
    direction, right, up = basis
    loc = centre + distance * direction
    cam.matrix_world = Matrix((
        (right[0], up[0], direction[0], loc[0]),
        (right[1], up[1], direction[1], loc[1]),
        (right[2], up[2], direction[2], loc[2]),
        (0, 0, 0, 1)))
    cam.data.shift_x, cam.data.shift_y = shift


def model_extent(result):
    """Centre and radius of everything drawn, for the clipping range."""
    import numpy as np
    pts = np.concatenate([np.asarray(a, np.float64).reshape(-1, 3) for a in (
        result.points, result.umbilic_position, result.surface_vertices)] + [np.zeros((0, 3))])
    lo, hi = (pts.min(0), pts.max(0)) if len(pts) else (np.zeros(3), np.zeros(3))
    return (lo + hi) / 2, float(np.linalg.norm(hi - lo)) / 2


class Framing:
    """The camera for each frame: one distance for all (a turntable does not zoom), each
    frame's own lens shift. A strip at the left or right can be kept free (for the key)."""

    def __init__(self, cam, points, up_name, args, extent):
        self.cam, self.points, self.args = cam, points, args
        self.tangents = half_tangents(cam.data, args.width, args.height)
        views = [(args.view[0] + 360.0 * i / max(args.turntable, 1), args.view[1])
                 for i in range(max(args.turntable, 1))]
        self.bases = [view_basis(up_name, *v) for v in views]
        self.extent = extent
        self.keep_free()

    def keep_free(self, left=0, right=0, top=0, bottom=0):
        """Frames the model in the picture less strips of these widths in pixels."""
        w, h = self.args.width, self.args.height
        tx, ty = self.tangents
        region = (tx * (w - left - right) / w, ty * (h - top - bottom) / h)
        # Where the region's centre lies in image-plane coordinates, from the frame's centre.
        self.region_offset = (tx * (left - right) / w, ty * (bottom - top) / h)
        fits = [fit_view(self.points, b, region, self.args.fill) for b in self.bases]
        self.centre = fits[0][0]
        self.distance = max(f[1] for f in fits)
        far_centre, far_radius = self.extent
        reach = self.distance + float(((far_centre - self.centre) ** 2).sum()) ** 0.5 + far_radius
        self.cam.data.clip_start, self.cam.data.clip_end = self.distance / 1000, 2 * reach

    def frame_centre(self, frame):
        """The frame's centre in image-plane coordinates: the framed points' projection is
        centred on the free region."""
        bmin, bmax, _ = projected_box(self.points, self.centre, self.bases[frame], self.distance)
        return (bmin + bmax) / 2 - self.region_offset

    def place(self, frame):
        """Points the camera for frame `frame` (0-based), centred by the lens shift (in units
        of the frame's longer side)."""
        shift = self.frame_centre(frame) / (2 * max(self.tangents))
        point_camera(self.cam, self.centre, self.distance, self.bases[frame],
                     tuple(float(v) for v in shift))

    def pixels(self, points, frame):
        """Pixel (column, row from the top) of each point in frame `frame`."""
        import numpy as np
        offset = self.frame_centre(frame)
        direction, right, up = self.bases[frame]
        d = points - self.centre
        depth = np.maximum(self.distance - d @ direction, 1e-12)
        x = ((d @ right) / depth - offset[0]) / self.tangents[0]
        y = ((d @ up) / depth - offset[1]) / self.tangents[1]
        return (x + 1) / 2 * self.args.width, (1 - y) / 2 * self.args.height


# --- Lights, world, engine --------------------------------------------------------------------

def add_lights(bpy, scene, cam):
    """Sun lights parented to the camera, so every view and every turntable frame is lit
    alike."""
    from mathutils import Vector
    for name, energy, travel in LIGHTS:
        light = bpy.data.lights.new("Ridges " + name, "SUN")
        light.energy = energy
        obj = bpy.data.objects.new("Ridges " + name, light)
        obj.rotation_euler = Vector(travel).normalized().to_track_quat("-Z", "Y").to_euler()
        obj.parent = cam
        scene.collection.objects.link(obj)


def add_world(bpy, scene):
    """The camera sees the backdrop; the model is lit by a dim ambient (Light Path: is camera
    ray), so the backdrop's brightness does not wash the surface out."""
    world = bpy.data.worlds.new("Ridges world")
    world.color = BACKDROP[:3]
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    ambient, backdrop = nodes.new("ShaderNodeBackground"), nodes.new("ShaderNodeBackground")
    ambient.inputs["Color"].default_value = (*AMBIENT, 1)
    backdrop.inputs["Color"].default_value = (*BACKDROP, 1)
    mix, path = nodes.new("ShaderNodeMixShader"), nodes.new("ShaderNodeLightPath")
    out = nodes.new("ShaderNodeOutputWorld")
    links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    links.new(ambient.outputs["Background"], mix.inputs[1])
    links.new(backdrop.outputs["Background"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    scene.world = world


def eevee_engine(render):
    # Blender 4.2-4.x call Eevee BLENDER_EEVEE_NEXT; 3.x, 4.0-4.1 and 5.x BLENDER_EEVEE.
    for name in ("BLENDER_EEVEE_NEXT", "BLENDER_EEVEE"):
        try:
            render.engine = name
            return
        except TypeError:
            continue
    raise BatchError("this Blender has no Eevee engine")


def set_engine(scene, args):
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = args.width, args.height, 100
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA" if args.transparent else "RGB"
    r.film_transparent = args.transparent
    if args.engine == "WORKBENCH":
        r.engine = "BLENDER_WORKBENCH"
        shading = scene.display.shading
        shading.light, shading.color_type = "STUDIO", "MATERIAL"
        shading.show_cavity = False
        shading.background_type = "VIEWPORT"
        shading.background_color = BACKDROP
        scene.display.render_aa = "8"
    elif args.engine == "EEVEE":
        eevee_engine(r)
        scene.eevee.taa_render_samples = args.samples
        if hasattr(scene.eevee, "use_gtao"):  # 3.x-4.1; Eevee Next always does it
            scene.eevee.use_gtao = True
    else:
        r.engine = "CYCLES"
        scene.cycles.samples = args.samples
        scene.cycles.use_denoising = False
        scene.cycles.device = "CPU"
    standard_view(scene)


def standard_view(scene):
    """Standard keeps the ridge colours as the panel shows them; the lights are set for it."""
    v = scene.view_settings
    v.view_transform = "Standard"
    v.exposure, v.gamma = 0.0, 1.0
    try:
        v.look = "None"
    except TypeError:  # looks are named per view transform in 4.x
        pass


# --- Legend -----------------------------------------------------------------------------------

def shown_keys(collection, styles, ridge_types, type_key):
    """[(label, linear RGB)] of the ridge types drawn in the picture, and the umbilics."""
    import bpy
    depsgraph = bpy.context.evaluated_depsgraph_get()
    drawn = {}
    for obj in collection.objects:
        kind = obj.get(type_key)
        if obj.hide_render or (kind not in ridge_types and kind != "umbilics"):
            continue
        # What the filters leave is the evaluated geometry (Geometry Nodes), not the data.
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        if mesh is not None and len(mesh.vertices):
            drawn[kind] = True
        evaluated.to_mesh_clear()
    return [(k.replace("-", " ") if k != "umbilics" else "umbilic", styles.COLOURS[k])
            for k in (*ridge_types, "umbilics") if k in drawn]


def flat_material(bpy, name, rgb):
    m = bpy.data.materials.new(name)
    m.diffuse_color = (*rgb, 1)
    return m


def render_legend(bpy, keys, width, height, path):
    """Renders the key (a colour patch and a label per row, top left) with Workbench's flat
    light on a transparent background: Blender's own font, no other dependency."""
    scene = bpy.data.scenes.new("Ridges legend")
    r = scene.render
    r.engine = "BLENDER_WORKBENCH"
    r.resolution_x, r.resolution_y, r.resolution_percentage = width, height, 100
    r.film_transparent = True
    r.image_settings.file_format, r.image_settings.color_mode = "PNG", "RGBA"
    scene.display.shading.light, scene.display.shading.color_type = "FLAT", "MATERIAL"
    scene.display.render_aa = "16"
    standard_view(scene)
    # One Blender unit is one pixel: the orthographic camera spans the longer side.
    cam = bpy.data.objects.new("Ridges legend camera", bpy.data.cameras.new("Ridges legend"))
    cam.data.type, cam.data.ortho_scale = "ORTHO", max(width, height)
    cam.location = (width / 2, height / 2, 10)
    scene.collection.objects.link(cam)
    scene.camera = cam
    unit = max(11, round(min(width, height) / 30))  # text size in pixels
    if unit * (1.5 * len(keys) + 0.5) > height or unit * 12 > width:
        raise BatchError("--legend: the picture is too small for the key")
    ink = flat_material(bpy, "Ridges legend ink", (0.02, 0.02, 0.02))
    for i, (label, rgb) in enumerate(keys):
        base = height - unit * (1.5 * i + 1.2)
        patch = bpy.data.meshes.new(f"Ridges legend {label}")
        x0, x1, y0, y1 = unit * 0.2, unit * 1.8, base + unit * 0.05, base + unit * 0.6
        patch.from_pydata([(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)], [],
                          [(0, 1, 2, 3)])
        patch.materials.append(flat_material(bpy, f"Ridges legend {label}", rgb))
        scene.collection.objects.link(bpy.data.objects.new(patch.name, patch))
        text = bpy.data.curves.new(f"Ridges legend {label} text", "FONT")
        text.body, text.size = label, unit
        text.materials.append(ink)
        obj = bpy.data.objects.new(text.name, text)
        obj.location = (unit * 2.4, base, 0)
        scene.collection.objects.link(obj)
    r.filepath = path
    bpy.ops.render.render(write_still=True, scene=scene.name)
    if not os.path.isfile(path):
        raise BatchError("the legend's render was not written")
    return unit


def read_rgba(bpy, path):
    """(H, W, 4) float array of a PNG's stored values, top row first."""
    import numpy as np
    image = bpy.data.images.load(path)
    try:
        w, h = image.size
        px = np.empty(w * h * 4, np.float32)
        image.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(image)
    return px.reshape(h, w, 4)[::-1]


def write_rgba(bpy, pixels, path):
    import numpy as np
    h, w = pixels.shape[:2]
    image = bpy.data.images.new("Ridges picture", w, h, alpha=True)
    try:
        image.pixels.foreach_set(np.ascontiguousarray(pixels[::-1]).ravel())
        image.filepath_raw, image.file_format = path, "PNG"
        image.save()
    finally:
        bpy.data.images.remove(image)


def over(top, bottom):
    """Straight-alpha `top` over `bottom`, both (H, W, 4)."""
    import numpy as np
    at, ab = top[..., 3:], bottom[..., 3:]
    a = at + ab * (1 - at)
    rgb = (top[..., :3] * at + bottom[..., :3] * ab * (1 - at)) / np.maximum(a, 1e-6)
    return np.concatenate([rgb, a], axis=-1)


def legend_card(legend, unit):
    """The rendered key cropped to its ink, on a light translucent card."""
    import numpy as np
    ys, xs = np.nonzero(legend[..., 3] > 0.01)
    pad = max(2, unit // 2)
    crop = legend[max(ys.min() - pad, 0):ys.max() + pad + 1,
                  max(xs.min() - pad, 0):xs.max() + pad + 1]
    card = np.empty_like(crop)
    card[...] = (0.97, 0.97, 0.97, 0.85)
    return over(crop, card)


def corner_overlaps(occupied, size, margin):
    """{(row, column) of a corner rectangle's top left: occupied pixels it covers}, top left
    first, then top right, bottom left, bottom right."""
    h, w = occupied.shape
    ch, cw = size
    corners = [(margin, margin), (margin, w - cw - margin), (h - ch - margin, margin),
               (h - ch - margin, w - cw - margin)]
    return {c: int(occupied[c[0]:c[0] + ch, c[1]:c[1] + cw].sum()) for c in corners}


def occupancy(framing, points, frames):
    """Pixels any drawn point falls on, in any of the frames."""
    import numpy as np
    hit = np.zeros((framing.args.height, framing.args.width), bool)
    for f in frames:
        col, row = framing.pixels(points, f)
        inside = (col >= 0) & (col < hit.shape[1]) & (row >= 0) & (row < hit.shape[0])
        hit[row[inside].astype(int), col[inside].astype(int)] = True
    return hit


def key_card(bpy, keys, width, height):
    """(the key as an RGBA card, its text size in pixels)."""
    if not keys:
        raise BatchError("--legend: nothing is shown to make a key of")
    fd, path = tempfile.mkstemp(suffix=".png", prefix="ridges-legend-")
    os.close(fd)
    try:
        unit = render_legend(bpy, keys, width, height, path)
        return legend_card(read_rgba(bpy, path), unit), unit
    finally:
        os.remove(path)


class Legend:
    """The key, placed once for all frames in the corner the model leaves emptiest; when even
    that corner hides part of the model, the model is framed beside the key instead."""

    def __init__(self, bpy, keys, framing, drawn_points, frames):
        self.card, unit = key_card(bpy, keys, framing.args.width, framing.args.height)
        size, margin = self.card.shape[:2], max(2, unit // 2)
        if size[0] + 2 * margin > framing.args.height or size[1] + 2 * margin > framing.args.width:
            raise BatchError("--legend: the picture is too small for the key")
        overlaps = corner_overlaps(occupancy(framing, drawn_points, frames), size, margin)
        self.corner = min(overlaps, key=overlaps.get)
        if overlaps[self.corner] > 0.01 * size[0] * size[1]:
            # A strip beside or above/below the key, whichever leaves the model larger.
            row, col = self.corner
            side = {"left" if col == margin else "right": size[1] + 2 * margin}
            level = {"top" if row == margin else "bottom": size[0] + 2 * margin}
            distances = []
            for strip in (side, level):
                framing.keep_free(**strip)
                distances.append(framing.distance)
            framing.keep_free(**(side if distances[0] < distances[1] else level))
            overlaps = corner_overlaps(occupancy(framing, drawn_points, frames), size, margin)
            self.corner = min(overlaps, key=overlaps.get)

    def draw(self, bpy, path):
        picture = read_rgba(bpy, path)
        (r, c), (h, w) = self.corner, self.card.shape[:2]
        picture[r:r + h, c:c + w] = over(self.card, picture[r:r + h, c:c + w])
        write_rgba(bpy, picture, path)


def drawn_points(result, collection, type_key):
    """Every vertex of the surface shown and every ridge point, for placing the legend."""
    import numpy as np
    pts = [np.asarray(result.points, np.float64).reshape(-1, 3),
           np.asarray(result.umbilic_position, np.float64).reshape(-1, 3)]
    for obj in collection.objects:
        if obj.get(type_key) == "surface" and not obj.hide_render:
            pts.append(np.asarray(result.surface_vertices, np.float64).reshape(-1, 3))
    return np.concatenate(pts)


# --- The run ----------------------------------------------------------------------------------

def extract(bpy, args, json_path):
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


def add_camera(bpy, scene):
    cam_data = bpy.data.cameras.new("Ridges camera")
    cam_data.lens = 50
    cam_data.sensor_fit = "AUTO"
    cam = bpy.data.objects.new("Ridges camera", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    return cam


def output_paths(args, out):
    if args.turntable <= 0:
        return [out]
    stem, ext = os.path.splitext(out)
    return [f"{stem}_{i + 1:04d}{ext or '.png'}" for i in range(args.turntable)]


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
    styles = import_module(ridges.__name__ + ".styles")
    scene = bpy.context.scene
    clear_scene(bpy)
    configure(scene, args, list(result_mod.RIDGE_TYPES))
    json_path = os.path.splitext(out)[0] + ".json"
    t0 = time.perf_counter()
    extract(bpy, args, json_path)
    extract_seconds = time.perf_counter() - t0
    name = "polynomial" if args.polynomial else os.path.basename(args.input)
    collection = scene_result.source_collection(name)
    result = scene_result.result_of(collection) if collection is not None else None
    if result is None:
        raise BatchError("nothing extracted: no ridges, no umbilics and no surface")
    empty = result.ridge_count == 0 and len(result.umbilic_position) == 0
    if empty and args.no_surface:
        raise BatchError("nothing to render: no ridges, no umbilics, and --no-surface")
    for obj in collection.objects:
        if obj.get(scene_result.TYPE_KEY) == "surface":
            obj.hide_render = obj.hide_viewport = args.no_surface
    surface_material = bpy.data.materials.get("Ridges surface")
    if surface_material is not None:
        surface_material.diffuse_color = SURFACE_GREY

    points, on_surface = framed_points(result)
    up, why = up_axis(args, points)
    cam = add_camera(bpy, scene)
    add_lights(bpy, scene, cam)
    add_world(bpy, scene)
    set_engine(scene, args)
    framing = Framing(cam, points, up, args, model_extent(result))
    paths = output_paths(args, out)
    legend, keys = None, []
    if args.legend and not empty:
        keys = shown_keys(collection, styles, result_mod.RIDGE_TYPES, scene_result.TYPE_KEY)
        legend = Legend(bpy, keys, framing, drawn_points(result, collection,
                                                         scene_result.TYPE_KEY), range(len(paths)))
    t1 = time.perf_counter()
    for frame, path in enumerate(paths):
        framing.place(frame)
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True, scene=scene.name)
        if not os.path.isfile(path):
            raise BatchError(f"the render did not write {path}")
        if legend is not None:
            legend.draw(bpy, path)
    framed = (f"{len(points)} of {len(result.surface_vertices)} surface vertices"
              if on_surface else "the ridges (no surface)")
    key = f"legend: {', '.join(label for label, _ in keys)}; " if keys else ""
    filters = scene.ridges.filters()
    shown = (f"{int(result_mod.shown_ridges(result, filters).sum())} of {result.ridge_count} "
             f"ridges and {int(result_mod.kept_umbilics(result, filters).sum())} of "
             f"{len(result.umbilic_position)} umbilics shown")
    if empty:
        reason = f" ({result.notices[-1]})" if result.notices else ""
        shown = f"no ridges and no umbilics{reason}"
    print(f"ridges batch: {shown}; "
          f"up {up} ({why}); framed on {framed}; {key}extraction {extract_seconds:.1f} s, "
          f"rendering {time.perf_counter() - t1:.1f} s; wrote {', '.join(paths)} and {json_path}",
          flush=True)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        run(argv)
    except BatchError as e:
        print(f"ridges batch: error: {e}", file=sys.stderr, flush=True)
        sys.exit(1)


if __name__ == "__main__":
    main()
