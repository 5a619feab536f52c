#!/usr/bin/env python3
"""Add-on benchmark in headless Blender: Blender's primitives (UV sphere, Subdivision Surface
cube, Suzanne) and the bunny from selection to curves in the scene, and building the curves of a
100k-point result. Prints medians over repeated runs.

Usage (after the build):  python3 bench/addon_bench.py [--runs N]
It starts Blender itself (blender -b --factory-startup) with the add-on from this checkout and
the library from build/lib. The bunny part needs ../shared/data and is skipped without it.
"""
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUNNY = os.path.join(ROOT, "..", "shared", "data", "meshes", "bunny.ply")


def outside_blender():
    env = dict(os.environ, RIDGES_LIBRARY=os.path.join(ROOT, "build", "lib", "libridges.so"))
    env["PATH"] = os.pathsep.join(["/usr/bin", env.get("PATH", "")])  # Blender's system Python
    cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
           os.path.abspath(__file__), "--"] + sys.argv[1:]
    return subprocess.run(cmd, env=env).returncode


def inside_blender():
    import bpy
    import numpy as np
    sys.path.insert(0, ROOT)
    import addon  # the add-on package from this checkout (relative imports only)
    addon.register()
    from addon import result as R
    from addon import scene_result

    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    runs = int(argv[argv.index("--runs") + 1]) if "--runs" in argv else 3
    print(f"add-on benchmark, Blender {bpy.app.version_string}, {os.cpu_count()} cores, "
          f"median of {runs}")

    def ridge_points(coll):
        """Points of the ridge objects (point meshes drawn as curves by Geometry Nodes)."""
        if coll is None:  # nothing found (a sphere): no collection is added
            return 0
        return sum(len(o.data.vertices) for o in coll.objects
                   if o.get(scene_result.TYPE_KEY) not in (None, "umbilics", "surface"))

    def click_to_curves(obj):
        for o in bpy.context.scene.objects:
            o.select_set(o == obj)
        bpy.context.view_layer.objects.active = obj
        times = []
        for _ in range(runs):
            t = time.perf_counter()
            assert bpy.ops.ridges.extract() == {"FINISHED"}
            times.append(time.perf_counter() - t)
        return times, ridge_points(scene_result.source_collection(obj.name))

    # 0. Blender's primitives as a user adds them (issue 14: under 2 s each, click to curves).
    primitives = [("UV sphere", lambda: bpy.ops.mesh.primitive_uv_sphere_add(), 0),
                  ("cube, Subdivision Surface 2", lambda: bpy.ops.mesh.primitive_cube_add(), 2),
                  ("Suzanne", lambda: bpy.ops.mesh.primitive_monkey_add(), 0),
                  ("Suzanne, Subdivision Surface 2", lambda: bpy.ops.mesh.primitive_monkey_add(), 2)]
    for name, add, levels in primitives:
        add()
        obj = bpy.context.active_object
        if levels:
            mod = obj.modifiers.new("subsurf", "SUBSURF")
            mod.levels = mod.render_levels = levels
        times, points = click_to_curves(obj)
        print(f"{name}, click to curves: {statistics.median(times):.2f} s "
              f"(runs {', '.join(f'{x:.2f}' for x in times)}; {points} curve points; target 2 s)")
        bpy.data.objects.remove(obj)

    # 1. The bunny: selection to curves (mesh evaluation, distance field, extraction, curves).
    if os.path.isfile(BUNNY):
        bpy.ops.import_mesh.ply(filepath=BUNNY)
        bunny = bpy.context.selected_objects[0]
        times, points = click_to_curves(bunny)
        print(f"bunny, selection to curves: {statistics.median(times):.2f} s "
              f"(runs {', '.join(f'{x:.2f}' for x in times)}; {points} curve points; target 20 s)")
    else:
        print("bunny: ../shared/data is not here; skipped")

    # 2. Curves for a 100k-point result: 1000 ridges of 100 points, classes changing in runs.
    rng = np.random.default_rng(1)
    n_r, per = 1000, 100
    n = n_r * per
    t = np.linspace(0, 2 * np.pi, per)
    pts = np.concatenate([np.stack([np.cos(t) + i, np.sin(t), np.full(per, 0.01 * i)], 1)
                          for i in range(n_r)])
    cls = np.repeat(rng.integers(0, 3, n // 25), 25).astype(np.int8)
    res = R.RidgeResult(
        points=pts, offsets=np.arange(0, n + 1, per), point_class=cls, k1=np.zeros(n),
        k2=np.zeros(n), residual=np.zeros(n), curvature=rng.integers(0, 2, n_r).astype(np.int8),
        closed=np.zeros(n_r, np.int8), ends=np.zeros((n_r, 2), np.int8), length=np.ones(n_r),
        strength=np.ones(n_r), sharpness=np.ones(n_r),
        umbilic_position=rng.random((200, 3)), umbilic_index=np.zeros(200),
        umbilic_kind=np.zeros(200, np.int8), umbilic_ridges=np.ones(200, np.int32),
        umbilic_k=np.ones(200), surface_vertices=np.zeros((0, 3), np.float32),
        surface_triangles=np.zeros((0, 3), np.int32), diagonal=1000.0)
    build, redraw = [], []
    for _ in range(max(runs, 5)):
        t0 = time.perf_counter()
        coll = scene_result.build(bpy.context.scene, "bench", res)
        build.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        scene_result.redraw(coll, R.Filters(), 0.002)
        redraw.append(time.perf_counter() - t0)
    print(f"curves for {n} points ({ridge_points(coll)} drawn): build {statistics.median(build):.3f} s, "
          f"live redraw {statistics.median(redraw):.3f} s (target 1 s)")


if __name__ == "__main__":
    try:
        import bpy  # noqa: F401
    except ImportError:
        sys.exit(outside_blender())
    inside_blender()
