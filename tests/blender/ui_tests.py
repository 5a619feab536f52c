"""The operator as a UI user meets it: modal with a timer, progress, ESC cancels. Needs a window,
so it runs in Blender under Xvfb with simulated events (run_blender_tests.py starts it):

  xvfb-run blender --factory-startup --enable-event-simulate --python ui_tests.py -- \
      --zip ZIP [--screenshot PNG]

Checks run from a timer inside Blender's event loop; the process exits 0 when all pass.
With --screenshot it also saves a picture of the panel beside ridges on a mesh (for the README).
"""
import math
import os
import sys
import time
import traceback

import bmesh
import bpy

ARGS = {}
FAILURES = []


def check(cond, what):
    print(("ok: " if cond else "FAILED: ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return window, area, region


def ellipsoid(name, radii=(3.0, 2.0, 1.0)):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=192, v_segments=96, radius=1.0)
    bm.to_mesh(mesh)
    bm.free()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj.scale = radii
    return obj


def activate(obj):
    for o in bpy.context.scene.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def invoke_extract():
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        return bpy.ops.ridges.extract("INVOKE_DEFAULT")


# Stage names while a mesh becomes a field (run/extraction_run.cpp, readers/mesh_field.cpp).
LOADING_STAGES = ("starting", "queued", "loading", "mesh to distance field", "smoothing",
                  "fitting the field")


def press_escape_and_wait(operators):
    """ESC in the window, then waits (at most 30 s) until no job is running."""
    window = bpy.context.window_manager.windows[0]
    window.event_simulate(type="ESC", value="PRESS")
    window.event_simulate(type="ESC", value="RELEASE")
    t0 = time.perf_counter()
    while operators.running and time.perf_counter() - t0 < 30:
        yield 0.05


def snapshot():
    return {p: sorted(b.name for b in getattr(bpy.data, p))
            for p in ("objects", "collections", "curves", "meshes")}


def steps():
    """A generator of waits (seconds) between checks, driven by a Blender timer."""
    bpy.ops.preferences.addon_install(filepath=ARGS["zip"], overwrite=True)
    bpy.ops.preferences.addon_enable(module="ridges")
    from ridges import operators, scene_result
    bpy.data.objects.remove(bpy.data.objects["Cube"])

    # 1. Modal extraction: returns at once, the job runs, the result arrives later.
    obj = ellipsoid("ModalEllipsoid")
    activate(obj)
    t0 = time.perf_counter()
    check(invoke_extract() == {"RUNNING_MODAL"}, "invoke returns RUNNING_MODAL")
    check("ModalEllipsoid" in operators.running, "the panel sees the running job")
    while scene_result.source_collection(obj.name) is None and time.perf_counter() - t0 < 120:
        yield 0.2
    coll = scene_result.source_collection(obj.name)
    check(coll is not None, "the modal job's result reached the scene")
    if coll is not None:
        kinds = sorted(o.get("ridge_type", "") for o in coll.objects)
        check("max-crest" in kinds and "umbilics" in kinds, f"result objects {kinds}")
        umb = next(o for o in coll.objects if o.get("ridge_type") == "umbilics")
        check(len(umb.data.vertices) == 4, f"{len(umb.data.vertices)} umbilics (4 expected)")
    check(not operators.running, "nothing is left running")

    # The result is plain data: undo takes it away, redo brings it back with working filters.
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.ed.undo()
    yield 0.3
    check(scene_result.source_collection("ModalEllipsoid") is None, "undo removes the result")
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.ed.redo()
    yield 0.3
    coll = scene_result.source_collection("ModalEllipsoid")
    check(coll is not None, "redo brings the result back")
    if coll is not None:
        crest = next(o for o in coll.objects if o.get("ridge_type") == "max-crest")
        settings = bpy.context.scene.ridges
        shown = len(crest.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.vertices)
        settings.min_length = 5.0
        hidden = len(crest.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.vertices)
        settings.property_unset("min_length")
        check(shown > 0 and hidden == 0, f"filters work after redo ({shown} -> {hidden})")
    obj = bpy.data.objects["ModalEllipsoid"]  # undo replaced every datablock

    # 2. ESC cancels a long job and leaves the scene as it was. Unsmoothed facets at a fine
    # resolution give thousands of ridges: a long tracing stage.
    slow = ellipsoid("SlowEllipsoid")
    activate(slow)
    settings = bpy.context.scene.ridges
    settings.resolution, settings.smoothing = 256, 0
    before = snapshot()
    check(invoke_extract() == {"RUNNING_MODAL"}, "second invoke returns RUNNING_MODAL")
    t0 = time.perf_counter()
    seen = set()  # (stage, percent) shown while the mesh becomes a field
    while operators.running.get("SlowEllipsoid", (0, "loading"))[1] in LOADING_STAGES \
            and time.perf_counter() - t0 < 60:
        progress, stage = operators.running.get("SlowEllipsoid", (0, "loading"))
        seen.add((stage, int(100 * progress)))
        yield 0.1
    check(len(seen) >= 3, f"the progress moves while loading: {sorted(seen)}")
    yield 0.5
    check("SlowEllipsoid" in operators.running,
          f"the slow job is running: {operators.running.get('SlowEllipsoid')}")
    t0 = time.perf_counter()
    yield from press_escape_and_wait(operators)
    # Uninterrupted, this job goes on for tens of seconds (measured here: ESC ends it in 1-4 s,
    # the time for the workers to reach their next cancellation check).
    check(not operators.running and time.perf_counter() - t0 < 10,
          f"ESC ended the job ({time.perf_counter() - t0:.1f} s)")
    check(scene_result.source_collection(slow.name) is None, "no result for the cancelled job")
    check(snapshot() == before, "the scene is as it was before the cancelled job")
    settings.property_unset("resolution")
    settings.property_unset("smoothing")
    bpy.data.objects.remove(slow)

    # 3. ESC while the mesh becomes a distance field (resolution 512: many seconds of loading)
    # ends the job within 2 s too: cancel reaches the conversion.
    # Case 1's curves are drawn at every progress redraw (software GL here): removed first, so
    # the time measured is the job's, not the viewport's.
    scene_result.remove(obj.name)
    bpy.data.objects.remove(obj)
    big = ellipsoid("BigEllipsoid")
    activate(big)
    settings.resolution = 512
    before = snapshot()
    check(invoke_extract() == {"RUNNING_MODAL"}, "third invoke returns RUNNING_MODAL")
    # The UI's own frame time (software GL redraws at each progress update) adds to what the
    # test sees: it is measured and allowed for, twice (the ESC event, then the last poll).
    ticks = [time.perf_counter()]
    for _ in range(4):
        yield 0.05
        ticks.append(time.perf_counter())
    frame = sorted(b - a for a, b in zip(ticks, ticks[1:]))[2]
    stage = operators.running.get("BigEllipsoid", (0, "?"))[1]
    check(stage in LOADING_STAGES, f"the big job is still loading ({stage})")
    t0 = time.perf_counter()
    yield from press_escape_and_wait(operators)
    took = time.perf_counter() - t0
    check(not operators.running and took < 2 + 2 * frame,
          f"ESC while loading ended the job ({took:.1f} s, UI frame {frame:.2f} s)")
    check(snapshot() == before, "the scene is as it was before the job cancelled in loading")
    settings.property_unset("resolution")
    bpy.data.objects.remove(big)

    if ARGS.get("screenshot"):
        yield from screenshot(ARGS["screenshot"])


def screenshot(path):
    """The sidebar's Ridges tab beside the ridges of a subdivided cube (modifiers applied)."""
    from ridges import scene_result
    window, area, region = view3d()
    sources = [o.name for o in bpy.context.scene.objects
               if o.type == "MESH" and "ridge_type" not in o and o.parent is None]
    for name in sources:
        scene_result.remove(name)
        bpy.data.objects.remove(bpy.data.objects[name])
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.mesh.primitive_cube_add(size=2)
    cube = bpy.context.active_object
    cube.name = "RoundedCube"
    cube.modifiers.new("Subdivision", "SUBSURF").levels = 3
    cube.scale = (1.3, 1.0, 0.8)
    bpy.ops.object.shade_smooth()
    activate(cube)
    # The ridges are lifted over the cube's own facets: the mesh is shown as it is.
    settings = bpy.context.scene.ridges
    settings.thickness = 0.002
    check(bpy.ops.ridges.extract() == {"FINISHED"}, "the rounded cube's ridges")
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.shading.color_type = "MATERIAL"
    space.overlay.show_floor = False
    space.overlay.show_axis_x = space.overlay.show_axis_y = False
    space.overlay.show_relationship_lines = False
    space.overlay.show_outline_selected = False
    activate(cube)
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.view3d.view_axis(type="FRONT")
        bpy.ops.view3d.view_orbit(angle=math.radians(30), type="ORBITLEFT")
        bpy.ops.view3d.view_orbit(angle=math.radians(25), type="ORBITUP")
        bpy.ops.view3d.view_selected()
    cube.select_set(False)
    yield 0.5
    # The sidebar opens on its first tab; Ctrl+Wheel over the tabs cycles to "Ridges" (last).
    ui = next(r for r in area.regions if r.type == "UI")
    x, y = ui.x + ui.width - 8, ui.y + ui.height // 2
    window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
    for _ in range(8):
        window.event_simulate(type="WHEELDOWNMOUSE", value="PRESS", x=x, y=y, ctrl=True)
        yield 0.1
    yield 0.5
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.screen.screenshot_area(filepath=path)
    check(os.path.isfile(path), f"screenshot {path}")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ARGS["zip"] = argv[argv.index("--zip") + 1]
    if "--screenshot" in argv:
        ARGS["screenshot"] = os.path.abspath(argv[argv.index("--screenshot") + 1])
    bpy.context.preferences.view.show_splash = False  # the splash would take the events
    gen = steps()

    def tick():
        try:
            return next(gen)
        except StopIteration:
            code = 1 if FAILURES else 0
        except Exception:
            traceback.print_exc()
            FAILURES.append("exception")
            code = 1
        print(f"ui tests: {len(FAILURES)} failed" if code else "ui tests: all passed", flush=True)
        os._exit(code)

    bpy.app.timers.register(tick, first_interval=0.5)


main()
