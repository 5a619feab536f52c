"""The add-on in headless Blender: install the zip, enable it, extract from meshes and volumes,
check the scene against the native result and the ellipsoid's closed form, bad inputs.

Run by run_blender_tests.py:  blender -b --factory-startup --python-exit-code 1 --python
blender_tests.py -- --zip ZIP --cli RIDGES_CLI --case main|no-library
"""
import argparse
import math
import os
import subprocess
import sys
import unittest

import bmesh
import bpy
import numpy as np
from mathutils import Euler, Matrix, Vector

ARGS = None
A, B, C = 3.0, 2.0, 1.0  # ellipsoid semi-axes (DESIGN.md section 4)


def umbilics_body():
    ux = A * math.sqrt((A * A - B * B) / (A * A - C * C))
    uz = C * math.sqrt((B * B - C * C) / (A * A - C * C))
    return [Vector((sx * ux, 0, sz * uz)) for sx in (-1, 1) for sz in (-1, 1)]


def install_addon():
    bpy.ops.preferences.addon_install(filepath=ARGS.zip, overwrite=True)
    bpy.ops.preferences.addon_enable(module="ridges")
    import ridges
    return ridges


def new_object(name, data):
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def make_active(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    if obj is not None:
        obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def unit_sphere_mesh(name, segments=192, rings=96):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=rings, radius=1.0)
    bm.to_mesh(mesh)
    bm.free()
    return mesh


def ellipsoid_object(name="Ellipsoid"):
    """A unit UV sphere whose object transform makes it the ellipsoid, rotated and moved."""
    obj = new_object(name, unit_sphere_mesh(name))
    obj.scale = (A, B, C)
    obj.rotation_euler = Euler((0.3, -0.2, 0.5))
    obj.location = (1.0, -2.0, 0.5)
    bpy.context.view_layer.update()
    return obj


def evaluated_vertices(obj):
    """Vertex positions of the evaluated object (what the viewport draws)."""
    return evaluated_attributes(obj, ())["position"]


def evaluated_attributes(obj, names):
    """{name: array} of point attributes of the evaluated object, plus "position"."""
    e = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = e.to_mesh()
    try:
        out = {}
        co = np.empty(3 * len(mesh.vertices))
        mesh.vertices.foreach_get("co", co)
        out["position"] = co.reshape(-1, 3)
        for name in names:
            a = mesh.attributes[name]
            values = np.empty(len(a.data), np.float32 if a.data_type == "FLOAT" else np.int32)
            a.data.foreach_get("value", values)
            out[name] = values
        return out
    finally:
        e.to_mesh_clear()


def keep_facing(mesh, towards):
    """Deletes the ridge points whose surface normal (the lift direction) faces away."""
    n = len(mesh.vertices)
    if n == 0:
        return
    d = np.empty(3 * n, np.float32)
    mesh.attributes["lift_direction"].data.foreach_get("vector", d)
    away = d.reshape(-1, 3) @ np.array(towards) <= 0.05
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.verts.ensure_lookup_table()
    bmesh.ops.delete(bm, geom=[bm.verts[i] for i in np.flatnonzero(away)], context="VERTS")
    bm.to_mesh(mesh)
    bm.free()
    mesh.update()


def render_pixels(scene, name):
    """The scene rendered to a PNG, as an (H, W, 4) array."""
    path = os.path.join(os.environ["RIDGES_TMP"], name + ".png")
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path)
    try:
        return np.array(image.pixels[:]).reshape(image.size[1], image.size[0], 4)
    finally:
        bpy.data.images.remove(image)


def scene_snapshot():
    """Every datablock name the add-on could touch, and the scene's object list."""
    pools = ("objects", "collections", "materials", "curves", "meshes", "volumes", "node_groups")
    names = {p: sorted(b.name for b in getattr(bpy.data, p)) for p in pools}
    names["scene objects"] = sorted(o.name for o in bpy.context.scene.objects)
    return names


def write_ellipsoid_obj(path, segments=192, rings=96):
    """The ellipsoid as an OBJ file (for the CLI's convert), in its body frame."""
    with open(path, "w") as f:
        f.write("v 0 0 %r\n" % C)
        for i in range(1, rings):
            th = math.pi * i / rings
            for j in range(segments):
                ph = 2 * math.pi * j / segments
                f.write("v %r %r %r\n" % (A * math.sin(th) * math.cos(ph),
                                          B * math.sin(th) * math.sin(ph), C * math.cos(th)))
        f.write("v 0 0 %r\n" % -C)
        south = 2 + (rings - 1) * segments  # 1-based
        for j in range(segments):
            j1 = (j + 1) % segments
            f.write(f"f 1 {2 + j} {2 + j1}\n")
            last = 2 + (rings - 2) * segments
            f.write(f"f {south} {last + j1} {last + j}\n")
            for i in range(1, rings - 1):
                a, b = 2 + (i - 1) * segments, 2 + i * segments
                f.write(f"f {a + j} {b + j} {b + j1}\nf {a + j} {b + j1} {a + j1}\n")


class AddonTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ridges = install_addon()
        from ridges import bindings, node_groups, result, scene_result, sources, styles
        cls.bindings, cls.result, cls.scene_result = bindings, result, scene_result
        cls.sources, cls.styles, cls.node_groups = sources, styles, node_groups

    def extract(self, obj):
        make_active(obj)
        return bpy.ops.ridges.extract()

    def curves_of(self, source_name):
        c = self.scene_result.source_collection(source_name)
        self.assertIsNotNone(c, "no result collection")
        return c, {o["ridge_type"]: o for o in c.objects if "ridge_type" in o}

    def native_result(self, obj):
        started = self.sources.start(bpy.context, obj, bpy.context.scene.ridges)
        try:
            res = self.bindings.run(started.job)
        finally:
            started.cleanup()
        return res

    # -- the add-on as installed -------------------------------------------------------------
    def test_installed_from_the_zip(self):
        path = os.path.realpath(self.ridges.__file__)
        self.assertTrue(path.startswith(os.path.realpath(os.environ["RIDGES_TMP"])), path)
        self.assertTrue(os.path.isfile(os.path.join(os.path.dirname(path), "libridges.so")))
        self.assertTrue(hasattr(bpy.ops.ridges, "extract"))
        self.assertTrue(hasattr(bpy.context.scene, "ridges"))
        self.assertTrue(self.bindings.version())

    def test_typed_polylines_cut_ridges_at_class_changes(self):
        # Two ridges: a max ridge crest, crest, hyperbolic, hyperbolic and a short min ridge.
        R = self.result
        n = 7
        res = R.RidgeResult(
            points=np.arange(3 * n, dtype=float).reshape(n, 3), offsets=np.array([0, 4, n]),
            point_class=np.array([0, 0, 2, 2, 1, 1, 1], np.int8),
            k1=np.zeros(n), k2=np.zeros(n), residual=np.zeros(n),
            curvature=np.array([0, 1], np.int8), closed=np.zeros(2, np.int8),
            ends=np.zeros((2, 2), np.int8), length=np.array([3.0, 0.5]),
            strength=np.array([1.0, 1.0]), sharpness=np.array([1.0, 1.0]),
            umbilic_position=np.zeros((0, 3)), umbilic_index=np.zeros(0),
            umbilic_kind=np.zeros(0, np.int8), umbilic_ridges=np.zeros(0, np.int32),
            umbilic_k=np.zeros(0), surface_vertices=np.zeros((0, 3), np.float32),
            surface_triangles=np.zeros((0, 3), np.int32), diagonal=1.0)
        runs = {k: [list(i) for i in v] for k, v in R.typed_polylines(res).items() if v}
        # The crest run shares its last point with the hyperbolic run: the curve stays connected.
        self.assertEqual(runs, {"max-crest": [[0, 1, 2]], "max-hyperbolic": [[2, 3]],
                                "min-elliptic": [[4, 5, 6]]})
        # A ridge is shown when a point of a shown type is on it.
        only = R.Filters(types=("max-hyperbolic", "min-elliptic"))
        self.assertEqual(list(R.shown_ridges(res, only)), [True, True])
        self.assertEqual(list(R.shown_ridges(res, R.Filters(types=("max-crest",)))), [True, False])
        self.assertEqual(list(R.shown_ridges(res, R.Filters(types=("min-crest",)))), [False, False])
        runs = R.typed_polylines(res, R.Filters(min_length=1.0))
        self.assertEqual(runs["min-elliptic"], [])
        self.assertEqual(len(runs["max-crest"]), 1)

    # -- meshes --------------------------------------------------------------------------------
    def test_ellipsoid_mesh(self):
        # 0 is "automatic" for these: Blender must not clamp it up to the library's range.
        self.assertEqual(bpy.context.scene.ridges.resolution, 0)
        self.assertEqual(bpy.context.scene.ridges.scale, 0.0)
        obj = ellipsoid_object("EllipsoidMesh")
        self.assertEqual(self.extract(obj), {"FINISHED"})
        coll, typed = self.curves_of(obj.name)
        self.assertIn(coll.name, [c.name for c in bpy.context.scene.collection.children])
        types = self.result.RIDGE_TYPES
        self.assertEqual(sorted(k for k in typed if k in types), sorted(types))

        # Umbilics: the closed form moved by the object's world matrix, within 1 % of the
        # diagonal (issue 11's measure for meshed surfaces).
        um = typed["umbilics"]
        self.assertEqual(um.modifiers["Ridges"].node_group.name, self.node_groups.UMBILICS_GROUP)
        world = [obj.matrix_world @ Vector((p.x / A, p.y / B, p.z / C)) for p in umbilics_body()]
        got = [um.matrix_world @ v.co for v in um.data.vertices]
        self.assertEqual(len(got), 4)
        tolerance = 0.01 * 2 * (A * A + B * B + C * C) ** 0.5  # semi-axes A, B, C in world
        for p in got:
            self.assertLess(min((p - w).length for w in world), tolerance)
        self.assertEqual(len(evaluated_vertices(um)), 4 * 42)  # an icosphere on each

        # The ridge objects hold the native result split by type, every ridge (the filters
        # run in Geometry Nodes).
        native = self.native_result(obj)
        expected = self.result.typed_polylines(native)
        for kind in types:
            mesh = typed[kind].data
            self.assertEqual(len(mesh.vertices), sum(len(i) for i in expected[kind]), kind)
            self.assertEqual(len(mesh.edges), sum(len(i) - 1 for i in expected[kind]), kind)
        # The ellipsoid's ridge types (DESIGN.md section 4): crest z = 0, elliptic min x = 0,
        # hyperbolic max and min on y = 0. The elliptic min ridge is weak (k2 barely changes
        # across it: confidence about 0.4 on this mesh), so the default filter hides it.
        for kind in ("max-crest", "max-hyperbolic", "min-hyperbolic"):
            self.assertGreater(len(evaluated_vertices(typed[kind])), 0, kind)
        s = bpy.context.scene.ridges
        try:
            s.min_confidence = 0.0
            self.assertGreater(len(evaluated_vertices(typed["min-elliptic"])), 0)
        finally:
            s.property_unset("min_confidence")
        # Every ridge point lies on the ellipsoid (within the fitted field's accuracy).
        inverse = obj.matrix_world.inverted()
        worst = 0.0
        for kind in types:
            o = typed[kind]
            for v in o.data.vertices:
                worst = max(worst, abs((inverse @ (o.matrix_world @ v.co)).length - 1.0))
        self.assertLess(worst, 0.02)

        # Materials coloured by type, visible in every engine; crests thicker.
        for kind in types + ("umbilics",):
            mat = self.node_groups.get_input(typed[kind], "Material")
            self.assertEqual(tuple(round(c, 4) for c in mat.diffuse_color[:3]),
                             tuple(round(c, 4) for c in self.styles.COLOURS[kind]))
            base = mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value
            self.assertAlmostEqual(base[2], self.styles.COLOURS[kind][2], places=4)
        radius = {k: self.node_groups.get_input(typed[k], "Radius") for k in types}
        self.assertGreater(radius["max-crest"], radius["max-elliptic"])

    def test_attributes_reach_geometry_nodes(self):
        # The evaluated tubes (what shaders and later modifiers see) carry the result's
        # per-point attributes, equal to the native values.
        obj = ellipsoid_object("EllipsoidAttributes")
        self.extract(obj)
        _, typed = self.curves_of(obj.name)
        native = self.native_result(obj)
        s = bpy.context.scene.ridges
        ridge = np.repeat(np.arange(native.ridge_count), np.diff(native.offsets))
        for kind in ("max-crest", "min-hyperbolic"):
            ev = evaluated_attributes(typed[kind], ("k1", "k2", "class", "curvature", "ridge_id",
                                                    "confidence", "ridge_confidence",
                                                    "strength", "length", "sharpness"))
            self.assertGreater(len(ev["k1"]), 0, kind)
            ids = ev["ridge_id"].astype(int)
            self.assertTrue(np.all((ids >= 0) & (ids < native.ridge_count)))
            # Per ridge, the native values; per point, within the native ridge's range.
            np.testing.assert_allclose(ev["strength"], native.strength[ids], rtol=1e-5)
            np.testing.assert_allclose(ev["length"], native.length[ids] / native.diagonal,
                                       rtol=1e-5)
            self.assertTrue(np.all(ev["ridge_confidence"] >= s.min_confidence - 1e-6))
            for name in ("k1", "k2"):
                values = getattr(native, name)
                lo = np.array([values[ridge == i].min() for i in ids])
                hi = np.array([values[ridge == i].max() for i in ids])
                self.assertTrue(np.all((ev[name] >= lo - 1e-4) & (ev[name] <= hi + 1e-4)), name)
            curvature, cls = kind.split("-")
            self.assertTrue(np.all(ev["curvature"] == self.result.CURVATURES.index(curvature)))
            # A run's last point is the next run's first: it keeps its own class.
            self.assertGreater(np.mean(ev["class"] == self.result.CLASSES.index(cls)), 0.9)

    def test_filters_and_thickness_update_live(self):
        obj = ellipsoid_object("EllipsoidFilters")
        self.extract(obj)
        s = bpy.context.scene.ridges
        _, typed = self.curves_of(obj.name)
        ridge_kinds = [k for k in typed if k in self.result.RIDGE_TYPES]

        def shown():
            return {k: len(evaluated_vertices(typed[k])) for k in ridge_kinds}

        before = shown()
        radius = self.node_groups.get_input(typed["max-crest"], "Radius")
        try:
            s.show_max_crest = False
            self.assertTrue(typed["max-crest"].hide_render and typed["max-crest"].hide_viewport)
            s.show_max_crest = True
            self.assertFalse(typed["max-crest"].hide_render)
            s.min_length = 5.0  # longer than any ridge of the ellipsoid: nothing is left
            self.assertEqual(sum(shown().values()), 0)
            s.min_length = 0.0
            self.assertEqual(shown(), before)
            s.thickness *= 2
            self.assertAlmostEqual(self.node_groups.get_input(typed["max-crest"], "Radius"),
                                   2 * radius, places=6)
            # Umbilics are filtered with the ridges: the ellipsoid's are well above 0.5; one
            # made doubtful goes.
            um = typed["umbilics"]
            self.assertEqual(len(evaluated_vertices(um)), 4 * 42)
            um.data.attributes["confidence"].data[0].value = 0.2
            um.update_tag()
            self.assertEqual(len(evaluated_vertices(um)), 3 * 42)
            s.min_confidence = 0.1
            self.assertEqual(len(evaluated_vertices(um)), 4 * 42)
            s.show_umbilics = False
            self.assertTrue(typed["umbilics"].hide_render)
        finally:
            for name in ("thickness", "min_confidence", "show_umbilics"):
                s.property_unset(name)

    def test_result_lives_in_the_blend_file(self):
        # Saved, reopened: the ridges are there, the filters still work, and they follow
        # their source.
        obj = ellipsoid_object("EllipsoidSaved")
        self.extract(obj)
        path = os.path.join(os.environ["RIDGES_TMP"], "saved.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path)
        bpy.ops.wm.open_mainfile(filepath=path)
        obj = bpy.data.objects["EllipsoidSaved"]
        s = bpy.context.scene.ridges
        _, typed = self.curves_of(obj.name)
        crest = typed["max-crest"]
        self.assertIs(crest.parent, obj)
        before = len(evaluated_vertices(crest))
        self.assertGreater(before, 0)
        um = typed["umbilics"]
        positions = [um.matrix_world @ v.co for v in um.data.vertices]
        try:
            s.min_length = 5.0
            self.assertEqual(len(evaluated_vertices(crest)), 0)
            s.min_length = 0.0
            self.assertEqual(len(evaluated_vertices(crest)), before)
            obj.location += Vector((1.0, -2.0, 0.5))
            bpy.context.view_layer.update()
            moved = [um.matrix_world @ v.co for v in um.data.vertices]
            for p, q in zip(positions, moved):
                self.assertLess((q - p - Vector((1.0, -2.0, 0.5))).length, 1e-5)
        finally:
            s.property_unset("min_length")

    def test_ridges_show_above_the_surface(self):
        # A Workbench top view of a torus and of a subdivided cube: of the ridge pixels a front
        # view should show (ridge points facing the camera, rendered alone), at least 95 % show
        # with the source drawn too (issue 12; centred on the exact surface they were 79-85 %).
        scene = bpy.context.scene
        scene.render.engine = "BLENDER_WORKBENCH"
        scene.display.shading.color_type = "MATERIAL"
        scene.render.resolution_x = scene.render.resolution_y = 300
        scene.render.film_transparent = True
        camera = new_object("TopCamera", bpy.data.cameras.new("TopCamera"))
        camera.data.type, camera.data.ortho_scale = "ORTHO", 3.2
        camera.location = (0, 0, 10)
        scene.camera = camera
        s = bpy.context.scene.ridges
        s.min_confidence = 0.0  # every ridge, hidden or not by the default
        others = [o for o in scene.objects if not o.hide_render and o is not camera]
        for o in others:  # earlier tests' objects
            o.hide_render = True
        try:
            for name in ("Torus", "SubdividedCube"):
                if name == "Torus":
                    bpy.ops.mesh.primitive_torus_add()
                else:
                    bpy.ops.mesh.primitive_cube_add()
                    sub = bpy.context.active_object.modifiers.new("Subdivision", "SUBSURF")
                    sub.levels = sub.render_levels = 3
                obj = bpy.context.active_object
                obj.name = name
                bpy.ops.object.shade_smooth()
                self.assertEqual(bpy.ops.ridges.extract(), {"FINISHED"})
                coll, typed = self.curves_of(obj.name)
                typed["umbilics"].hide_render = True
                for kind in self.result.RIDGE_TYPES:
                    keep_facing(typed[kind].data, Vector((0, 0, 1)))
                obj.hide_render = True
                should = render_pixels(scene, f"{name}-ridges")[..., 3] > 0.5
                obj.hide_render = False
                rgb = render_pixels(scene, f"{name}-all")[..., :3]
                coloured = rgb.max(-1) - rgb.min(-1) > 0.12  # the surface is grey
                self.assertGreater(should.sum(), 1000, name)
                self.assertGreaterEqual((should & coloured).sum() / should.sum(), 0.95, name)
                self.scene_result.remove(obj.name)
                bpy.data.objects.remove(obj)
        finally:
            s.property_unset("min_confidence")
            scene.render.film_transparent = False
            bpy.data.objects.remove(camera)
            for o in others:
                o.hide_render = False

    def test_tiny_and_huge_objects(self):
        # The ellipsoid at 1 um and 10 km: the same umbilics, scaled (sent at size 1).
        for size in (1e-6, 1e4):
            mesh = unit_sphere_mesh(f"Sized{size:g}", 96, 48)
            obj = new_object(f"Sized{size:g}", mesh)
            obj.scale = (A * size, B * size, C * size)
            obj.location = (5 * size, 0, 0)
            bpy.context.view_layer.update()
            self.assertEqual(self.extract(obj), {"FINISHED"}, size)
            _, typed = self.curves_of(obj.name)
            um = typed["umbilics"]
            got = [(um.matrix_world @ v.co - obj.location) / size for v in um.data.vertices]
            self.assertEqual(len(got), 4, size)
            for p in got:
                self.assertLess(min((p - w).length for w in umbilics_body()), 0.05, size)
            ridge_k = evaluated_attributes(typed["max-crest"], ("k1",))["k1"]
            # The crest z = 0: k1 from 2 (at y = +-2) to 3 (at x = +-3), over the size.
            self.assertTrue(np.all((ridge_k * size > 1.8) & (ridge_k * size < 3.2)), size)

    def test_panel_menu_and_preferences(self):
        props = bpy.ops.ridges.extract.get_rna_type().properties
        for name in ("filepath", "polynomial", "box", "json_path"):
            self.assertTrue(props[name].is_hidden and props[name].is_skip_save, name)
        # Object > Extract Ridges: F3 search finds operators through the menus.
        from ridges import ui
        self.assertIn(ui.object_menu, bpy.types.VIEW3D_MT_object._dyn_ui_initialize())
        prefs = bpy.context.preferences.addons["ridges"].preferences
        self.assertEqual(prefs.threads, 0)
        # A new scene starts with the preferences' display defaults at its first extraction.
        prefs.min_length = 0.125
        scene = bpy.data.scenes.new("FreshScene")
        try:
            self.assertEqual(scene.ridges.min_length, 0.0)
            from ridges import preferences
            preferences.apply_defaults(scene.ridges)
            self.assertAlmostEqual(scene.ridges.min_length, 0.125)
            scene.ridges.min_length = 0.25
            preferences.apply_defaults(scene.ridges)  # once only
            self.assertAlmostEqual(scene.ridges.min_length, 0.25)
        finally:
            prefs.property_unset("min_length")
            bpy.data.scenes.remove(scene)

    def test_empty_result_adds_nothing(self):
        # A sphere has no ridges: a message, and no objects in the scene.
        mesh = bpy.data.meshes.new("IcoSphere")
        bm = bmesh.new()
        bmesh.ops.create_icosphere(bm, subdivisions=4, radius=1.0)
        bm.to_mesh(mesh)
        bm.free()
        obj = new_object("IcoSphere", mesh)
        make_active(obj)
        before = scene_snapshot()
        self.assertEqual(bpy.ops.ridges.extract(), {"FINISHED"})
        self.assertEqual(scene_snapshot(), before)
        self.assertIsNone(self.scene_result.source_collection(obj.name))

    def test_empty_result_of_a_polynomial_shows_its_surface(self):
        # A polynomial or a file has no object in the scene: with no ridges its surface, when
        # asked for, is added alone (what a batch render of a sphere shows), with the message.
        s = bpy.context.scene.ridges
        sphere = dict(polynomial="x^2+y^2+z^2-1", box=(-2, 2, -2, 2, -2, 2))
        before = scene_snapshot()
        self.assertEqual(bpy.ops.ridges.extract(**sphere), {"FINISHED"})
        self.assertEqual(scene_snapshot(), before, "no surface asked for: nothing to add")
        s.surface_mesh = True
        try:
            self.assertEqual(bpy.ops.ridges.extract(**sphere), {"FINISHED"})
        finally:
            s.surface_mesh = False
        collection = self.scene_result.source_collection("polynomial")
        self.assertIsNotNone(collection)
        try:
            kinds = {o.get(self.scene_result.TYPE_KEY): o for o in collection.objects}
            self.assertIn("surface", kinds)
            self.assertGreater(len(kinds.pop("surface").data.vertices), 1000)
            for kind, obj in kinds.items():
                self.assertEqual(len(obj.data.vertices), 0, kind)
        finally:
            self.scene_result.remove("polynomial")

    def test_extracting_again_replaces_the_result(self):
        obj = ellipsoid_object("EllipsoidAgain")
        self.extract(obj)
        names = sorted(o.name for o in self.curves_of(obj.name)[0].objects)
        self.extract(obj)
        collections = [c for c in bpy.data.collections if c.get("ridges_source") == obj.name]
        self.assertEqual(len(collections), 1)
        self.assertEqual(sorted(o.name for o in collections[0].objects), names)
        self.assertEqual(bpy.ops.ridges.remove(), {"FINISHED"})
        self.assertIsNone(self.scene_result.source_collection(obj.name))

    def test_isosurface_option(self):
        s = bpy.context.scene.ridges
        obj = ellipsoid_object("EllipsoidSurface")
        s.surface_mesh = True
        try:
            self.extract(obj)
        finally:
            s.surface_mesh = False
        _, typed = self.curves_of(obj.name)
        surf = typed["surface"].data
        self.assertGreater(len(surf.polygons), 1000)
        inverse = obj.matrix_world.inverted()
        worst = max(abs((inverse @ v.co).length - 1.0) for v in surf.vertices)
        self.assertLess(worst, 0.02)

    # -- volumes -------------------------------------------------------------------------------
    def test_vdb_volume(self):
        tmp = os.environ["RIDGES_TMP"]
        obj_path, vdb_path = os.path.join(tmp, "ellipsoid.obj"), os.path.join(tmp, "ellipsoid.vdb")
        write_ellipsoid_obj(obj_path)
        r = subprocess.run([ARGS.cli, "convert", obj_path, vdb_path, "--resolution", "64"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        volume = bpy.data.volumes.new("EllipsoidVolume")
        volume.filepath = vdb_path
        obj = new_object("EllipsoidVolume", volume)
        obj.location = (0.5, 0.25, -1.0)
        bpy.context.view_layer.update()
        self.assertEqual(self.extract(obj), {"FINISHED"})
        _, typed = self.curves_of(obj.name)
        got = [v.co.copy() for v in typed["umbilics"].data.vertices]
        self.assertEqual(len(got), 4)
        world = [p + obj.location for p in umbilics_body()]
        for p in got:
            self.assertLess(min((p - w).length for w in world), 2 * A / 64)
        native = self.native_result(obj)
        self.assertEqual(sum(len(o.data.vertices) for k, o in typed.items()
                             if k in self.result.RIDGE_TYPES),
                         sum(len(i) for v in self.result.typed_polylines(native).values()
                             for i in v))
        # A grid that the file does not have: a clear error naming the grids it has.
        s = bpy.context.scene.ridges
        s.grid = "density"
        try:
            before = scene_snapshot()
            with self.assertRaises(RuntimeError) as ctx:
                self.extract(obj)
            self.assertIn("has no grid 'density'", str(ctx.exception))
            self.assertEqual(scene_snapshot(), before)
        finally:
            s.grid = ""
        # The Feature scale reaches a volume object's VDB too: the grid is smoothed first, so
        # the umbilics move a little and stay near their places.
        s.scale = 0.6
        try:
            self.assertEqual(self.extract(obj), {"FINISHED"})
        finally:
            s.scale = 0.0
        _, typed = self.curves_of(obj.name)
        smoothed = [v.co.copy() for v in typed["umbilics"].data.vertices]
        self.assertEqual(len(smoothed), 4)
        for p in smoothed:
            self.assertLess(min((p - w).length for w in world), 3 * A / 64)
        self.assertGreater(max(min((p - q).length for q in got) for p in smoothed), 1e-4)

    def test_vdb_sequence_uses_the_current_frame(self):
        tmp = os.environ["RIDGES_TMP"]
        obj_path = os.path.join(tmp, "ellipsoid_seq.obj")
        write_ellipsoid_obj(obj_path)
        # Frame 2 is the ellipsoid grown by 1.5: its umbilics move out by that factor.
        with open(obj_path) as f:
            grown = "".join("v " + " ".join(repr(1.5 * float(x)) for x in line.split()[1:]) + "\n"
                            if line.startswith("v ") else line for line in f)
        grown_path = os.path.join(tmp, "ellipsoid_grown.obj")
        with open(grown_path, "w") as f:
            f.write(grown)
        for frame, src in ((1, obj_path), (2, grown_path)):
            r = subprocess.run([ARGS.cli, "convert", src,
                                os.path.join(tmp, f"seq_{frame:04d}.vdb"), "--resolution", "64"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
        volume = bpy.data.volumes.new("SequenceVolume")
        volume.filepath = os.path.join(tmp, "seq_0001.vdb")
        volume.is_sequence = True
        volume.frame_duration = 2
        volume.frame_start = 1
        obj = new_object("SequenceVolume", volume)
        bpy.context.scene.frame_set(2)
        try:
            self.assertEqual(self.extract(obj), {"FINISHED"})
        finally:
            bpy.context.scene.frame_set(1)
        _, typed = self.curves_of(obj.name)
        got = [v.co for v in typed["umbilics"].data.vertices]
        self.assertEqual(len(got), 4)
        for p in got:
            self.assertLess(min((p - 1.5 * w).length for w in umbilics_body()), 3 * A / 64)

    # -- cancelling ----------------------------------------------------------------------------
    def test_cancel(self):
        params = self.bindings.make_params(seed_spacing=0.002)
        job = self.bindings.Job.start_polynomial("x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8",
                                                 (-3, 3, -3, 3, -3, 3), params)
        job.cancel()
        self.assertEqual(job.wait(), self.bindings.CANCELLED)
        with self.assertRaises(self.bindings.RidgesError):
            job.fetch()
        job.free()

    # -- bad input leaves the scene as it was ---------------------------------------------------
    def assert_refused(self, obj, text):
        make_active(obj)
        before = scene_snapshot()
        with self.assertRaises(RuntimeError) as ctx:
            bpy.ops.ridges.extract()
        self.assertIn(text, str(ctx.exception))
        self.assertEqual(scene_snapshot(), before)

    def test_bad_inputs(self):
        self.assert_refused(new_object("EmptyMesh", bpy.data.meshes.new("EmptyMesh")),
                            "has no faces")
        self.assert_refused(new_object("NoFileVolume", bpy.data.volumes.new("NoFileVolume")),
                            "has no file")
        missing = bpy.data.volumes.new("MissingVolume")
        missing.filepath = "/nonexistent/missing.vdb"
        self.assert_refused(new_object("MissingVolume", missing), "MissingVolume")
        self.assert_refused(new_object("TestCamera", bpy.data.cameras.new("TestCamera")),
                            "'TestCamera' is a camera object")
        self.assert_refused(None, "no active object")
        # Refused by the native library (the job fails): its message reaches the user.
        bad = new_object("NanMesh", bpy.data.meshes.new("NanMesh"))
        bad.data.from_pydata([(0, 0, 0), (1, 0, 0), (0, math.nan, 0)], [], [(0, 1, 2)])
        self.assert_refused(bad, "is not finite")


class NoLibraryTest(unittest.TestCase):
    """The add-on enables without its library and says clearly why it cannot extract."""

    def test_missing_library_is_reported(self):
        import addon_utils
        bpy.ops.preferences.addon_install(filepath=ARGS.zip, overwrite=True)
        folder = [os.path.dirname(m.__file__) for m in addon_utils.modules()
                  if m.__name__ == "ridges"][0]
        os.remove(os.path.join(folder, "libridges.so"))
        bpy.ops.preferences.addon_enable(module="ridges")
        obj = ellipsoid_object()
        make_active(obj)
        before = scene_snapshot()
        with self.assertRaises(RuntimeError) as ctx:
            bpy.ops.ridges.extract()
        self.assertIn("cannot load the Ridges native library", str(ctx.exception))
        self.assertEqual(scene_snapshot(), before)


def main():
    global ARGS
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser()
    parser.add_argument("--zip", required=True)
    parser.add_argument("--cli", required=True)
    parser.add_argument("--case", default="main")
    ARGS = parser.parse_args(argv)
    case = AddonTest if ARGS.case == "main" else NoLibraryTest
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(case)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if not result.wasSuccessful():
        raise SystemExit(1)


main()
