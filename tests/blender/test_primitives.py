"""Blender's primitives, exported to OBJ by Blender itself, through `ridges extract` at its
defaults: spheres have no ridges and say so; the default cube has crests along its 12 edges
and nowhere else, and so has the cube with Subdivision Surface 3; Suzanne, an open mesh, is
closed by its winding number; the cylinder's ridges lie on it (its fit's own sheets past the cap
rims are not shown) and crest both rims.
    python3 test_primitives.py BLENDER RIDGES_CLI"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def edge_crests(ridges, near=0.1, bins=32):
    """For each of the default cube's 12 edges (|the other two coordinates| = 1), the share of
    its middle part (|t| <= 0.8: the corners are rounded) that crest segments of max ridges run
    along, within `near`; and how many crest points lie near no edge. Counting whole ridges
    instead would also judge where a ridge ends at the corners (a corner of the fitted cube is a
    degenerate umbilic, found at some corners and not at others: see the session 8 note)."""
    edges = []
    for axis in range(3):
        a, b = [k for k in range(3) if k != axis]
        edges += [(axis, {a: sa, b: sb}) for sa in (-1, 1) for sb in (-1, 1)]

    def edge_of(p):
        for e, (_, fixed) in enumerate(edges):
            if all(abs(p[k] - v) < near for k, v in fixed.items()):
                return e
        return None

    hit = [[False] * bins for _ in edges]
    stray = crest = 0
    for r in ridges:
        if r["curvature"] != "max":
            continue
        points, classes = r["points"], r["class"]
        for i, p in enumerate(points):
            if classes[i] != "crest":
                continue
            crest += 1
            e = edge_of(p)
            if e is None:
                stray += 1
            elif i + 1 < len(points) and classes[i + 1] == "crest" and edge_of(points[i + 1]) == e:
                axis = edges[e][0]
                lo, hi = sorted((p[axis], points[i + 1][axis]))
                for k in range(bins):
                    if lo <= -0.8 + 1.6 * (k + 0.5) / bins <= hi:
                        hit[e][k] = True
    return [round(sum(h) / bins, 2) for h in hit], stray, crest


def subdivided_cube_crests(ridges):
    """Blender's default cube with Subdivision Surface 3 is nearly round (faces at 0.84, edge
    midpoints at 0.61, 0.61, corners at 0.5, 0.5, 0.5); its edge crests lie in the cube's
    diagonal planes by symmetry. For each of the 12 edges, whether a max ridge runs through its
    midpoint in its diagonal plane (|a| = |b| within 0.03 along the whole ridge, the third
    coordinate 0 within 0.05 somewhere); and the share of all ridge length on such ridges."""
    found, on, total = set(), 0.0, 0.0
    for r in ridges:
        pts = r["points"]
        length = sum(sum((p[k] - q[k]) ** 2 for k in range(3)) ** 0.5 for p, q in zip(pts, pts[1:]))
        total += length
        if r["curvature"] != "max":
            continue
        mid = pts[len(pts) // 2]
        axis = min(range(3), key=lambda k: abs(mid[k]))
        a, b = [k for k in range(3) if k != axis]
        if all(abs(abs(p[a]) - abs(p[b])) < 0.03 and min(abs(p[a]), abs(p[b])) > 0.45
               for p in pts) and min(abs(p[axis]) for p in pts) < 0.05:
            found.add((axis, mid[a] > 0, mid[b] > 0))
            on += length
    return len(found), on / total if total else 0.0


def cylinder_distance(p):
    """Distance from p to the surface of Blender's default cylinder (radius 1, |y| <= 1 in the
    y-up OBJ; its 32-gon is within 0.005 of the circle)."""
    r, y = math.hypot(p[0], p[2]), abs(p[1])
    if r <= 1 and y <= 1:
        return min(1 - r, 1 - y)
    return math.hypot(max(r - 1, 0), max(y - 1, 0))


def rim_cover(ridges, y, near=0.15, bins=32):
    """How many of `bins` azimuth sectors of the rim circle at height y max ridges pass within
    `near` of."""
    hit = set()
    for r in ridges:
        if r["curvature"] != "max":
            continue
        for p in r["points"]:
            if abs(p[1] - y) < near and abs(math.hypot(p[0], p[2]) - 1) < near:
                hit.add(int((math.atan2(p[2], p[0]) + math.pi) / (2 * math.pi) * bins) % bins)
    return len(hit)


def main():
    blender, cli = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                        os.path.join(HERE, "export_primitives.py"), "--", tmp],
                       check=True, capture_output=True, timeout=300)
        failures = []
        for name in ("uv_sphere", "ico_sphere", "low_uv_sphere", "cube", "cube_subsurf", "suzanne",
                     "cone", "cylinder", "plane", "grid"):
            out = os.path.join(tmp, name + ".json")
            run = subprocess.run([cli, "extract", os.path.join(tmp, name + ".obj"), "-o", out],
                                 capture_output=True, text=True, timeout=300)
            if run.returncode != 0:
                failures.append(f"{name}: exit {run.returncode}: {run.stderr}")
                continue
            result = json.load(open(out))
            ridges = result["ridges"]
            if name.endswith("sphere"):
                if ridges or result["umbilics"]:
                    failures.append(f"{name}: {len(ridges)} ridges, {len(result['umbilics'])} "
                                    "umbilics (a sphere has none)")
                if not any("sphere" in n for n in result["stats"]["notes"]):
                    failures.append(f"{name}: no note says it is a sphere: {result['stats']['notes']}")
            elif name == "suzanne":
                # Open: the winding number gives it an inside (a notice says so); the unsigned
                # distance shell it had before had ridges on both sides (3,028 of them).
                notes = result["stats"]["notes"] + [n for n in run.stderr.splitlines()]
                if not any("winding number" in n for n in notes):
                    failures.append(f"suzanne: no note of its winding number: {notes}")
                if any("shell" in n for n in notes):
                    failures.append(f"suzanne: fell back to a shell: {notes}")
                if not 10 <= len(ridges) <= 1000:
                    failures.append(f"suzanne: {len(ridges)} ridges")
            elif name in ("plane", "grid"):
                # Open sheets: fitted, told apart at their own winding-number level; flat, so
                # nothing to show (3,742 and 3,338 ridges on a shell around them until session 22).
                notes = result["stats"]["notes"] + [n for n in run.stderr.splitlines()]
                if ridges or result["umbilics"]:
                    failures.append(f"{name}: {len(ridges)} ridges, {len(result['umbilics'])} "
                                    "umbilics (a plane has none)")
                if not any("open sheet" in n for n in notes) or any("shell" in n for n in notes):
                    failures.append(f"{name}: not fitted as an open sheet: {notes}")
                if not any("flat" in n for n in result["stats"]["notes"]):
                    failures.append(f"{name}: no note says it is flat: {notes}")
            elif name == "cone":
                # Its base rim, one closed crest on the circle of radius 1 at y = -1 (the OBJ is
                # y-up), and nothing else (106 ridges while the confidence took the capped noise).
                rim = [r for r in ridges if r["curvature"] == "max" and r["closed"] and
                       all(abs(p[1] + 1) < 0.1 and abs(math.hypot(p[0], p[2]) - 1) < 0.1
                           for p in r["points"])]
                if len(ridges) != 1 or len(rim) != 1:
                    failures.append(f"cone: {len(ridges)} ridges, {len(rim)} of them its rim")
            elif name == "cylinder":
                # Its fit closes a thin ring past each cap's rim, 0.26-0.31 off the mesh; 14
                # ridges on them (two 6.2 long) were shown until their confidence became 0 there.
                far = max([cylinder_distance(p) for r in ridges for p in r["points"]] +
                          [cylinder_distance(u["position"]) for u in result["umbilics"]],
                          default=0)
                cover = [rim_cover(ridges, y) for y in (1, -1)]
                if far > 0.1 or min(cover) < 29:
                    failures.append(f"cylinder: a ridge or umbilic {far:.3f} off the mesh (0.1 "
                                    f"at most); its rims crested in {cover} of 32 sectors")
            elif name == "cube_subsurf":
                edges, share = subdivided_cube_crests(ridges)
                if edges < 12 or share < 0.9:
                    failures.append(f"cube_subsurf: crests through {edges} of its 12 edge "
                                    f"midpoints, {share:.2f} of the ridge length on them")
            else:
                coverage, stray, crest = edge_crests(ridges)
                if len(ridges) != 12:  # 56 while the confidence took the capped noise
                    failures.append(f"cube: {len(ridges)} ridges, not its 12 edge crests")
                if min(coverage) < 0.9 or stray > 0.02 * crest:
                    failures.append(f"cube: crest cover of its 12 edges {coverage} (need 0.9 "
                                    f"each), {stray} of {crest} crest points off the edges")
            print(f"{name}: {len(ridges)} ridges, {len(result['umbilics'])} umbilics")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    print("primitives: ok")


main()
