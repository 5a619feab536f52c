#!/usr/bin/env python3
"""Ridges against CGAL's Ridges_3 on the shared meshes: whole-process wall time of
`ridges extract MESH` and of bench/vs_cgal/ridges_cgal (2-ring cubic jets, max/min/crest ridges,
umbilics) on the same OFF file, run in turn, and a Markdown table of medians, ridge counts and
points per polyline. A benchmark, not a test: CI has no CGAL.

Usage (after the main build; needs ../shared/data and Debian's libcgal-dev):
  python3 bench/vs_cgal.py [--runs N] [MESH ...]
MESH: camel screwdriver fandisk moai (the default) or bunny armadillo max-planck (converted to OFF).
RIDGES_CLI=path picks another build of the tool.
"""
import json, os, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(ROOT, "..", "shared", "data", "meshes")
CLI = os.environ.get("RIDGES_CLI") or os.path.join(ROOT, "build", "bin", "ridges")
SOURCE = os.path.join(ROOT, "bench", "vs_cgal")
BUILD = os.path.join(ROOT, "build-cgal")
CGAL_TOOL = os.path.join(BUILD, "ridges_cgal")
OFF_MESHES = ["camel", "screwdriver", "fandisk", "moai"]
OTHER_MESHES = {"bunny": "bunny.ply", "armadillo": "armadillo.obj", "max-planck": "max-planck.obj"}


def build_cgal_tool():
    """Builds the comparator when missing or older than its source; False when CGAL is absent."""
    if not os.path.exists("/usr/include/CGAL/Ridges.h"):
        return False
    newest = max(os.path.getmtime(os.path.join(SOURCE, f)) for f in os.listdir(SOURCE))
    if os.path.exists(CGAL_TOOL) and os.path.getmtime(CGAL_TOOL) >= newest:
        return True
    print("vs_cgal: building the CGAL comparator (about a minute)", file=sys.stderr)
    for step in (["cmake", "-S", SOURCE, "-B", BUILD, "-G", "Ninja"], ["cmake", "--build", BUILD]):
        if subprocess.run(step, stdout=subprocess.DEVNULL).returncode != 0:
            return False
    return True


def to_off(source, target):
    """Writes the triangles of an ASCII OBJ or PLY (as the shared ones are) to an OFF file."""
    points, faces = [], []
    with open(source) as f:
        if source.endswith(".ply"):
            counts, line = {}, f.readline()
            while line.strip() != "end_header":
                if line.startswith("element"):
                    _, name, n = line.split()
                    counts[name] = int(n)
                line = f.readline()
            points = [f.readline().split()[:3] for _ in range(counts["vertex"])]
            faces = [f.readline().split()[1:] for _ in range(counts["face"])]
        else:
            for line in f:
                if line.startswith("v "):
                    points.append(line.split()[1:4])
                elif line.startswith("f "):  # "f a/t/n ...": keep the 1-based vertex index
                    faces.append([str(int(w.split("/")[0]) - 1) for w in line.split()[1:]])
    with open(target, "w") as f:
        f.write(f"OFF\n{len(points)} {len(faces)} 0\n")
        f.writelines(" ".join(p) + "\n" for p in points)
        f.writelines(f"{len(face)} {' '.join(face)}\n" for face in faces)


def timed(command):
    t0 = time.perf_counter()
    run = subprocess.run(command, capture_output=True, text=True)
    return time.perf_counter() - t0, run


def compare(name, off, runs, tmp):
    """Median seconds and counts of both, run alternately so that noise hits both alike."""
    out = os.path.join(tmp, "ours.json")
    ours, cgal, cgal_run = [], [], None
    for _ in range(runs):
        seconds, run = timed([CLI, "extract", off, "-o", out])
        if run.returncode != 0:
            return f"| {name} | failed: {run.stderr.strip()[:80]} | | | | | |"
        ours.append(seconds)
        seconds, cgal_run = timed([CGAL_TOOL, off])
        if cgal_run.returncode != 0:  # e.g. a non-manifold mesh Surface_mesh refuses
            return f"| {name} | {statistics.median(ours):.2f} | failed: " \
                   f"{(cgal_run.stderr.strip() or f'exit {cgal_run.returncode}')[:80]} | | | | |"
        cgal.append(seconds)
    with open(out) as f:
        result = json.load(f)
    our_ridges = len(result["ridges"])
    our_points = sum(len(r["points"]) for r in result["ridges"])
    theirs = json.loads(cgal_run.stdout)
    # Crest lines are pieces of the max and min lines, computed (and timed) but not counted again.
    cgal_ridges = theirs["ridges"]["max"] + theirs["ridges"]["min"]
    cgal_points = theirs["points"]["max"] + theirs["points"]["min"]
    t_ours, t_cgal = statistics.median(ours), statistics.median(cgal)
    return (f"| {name} | {t_ours:.2f} | {t_cgal:.2f} | {t_ours / t_cgal:.1f} | "
            f"{our_ridges} / {cgal_ridges} | {our_points / max(our_ridges, 1):.1f} / "
            f"{cgal_points / max(cgal_ridges, 1):.1f} | {len(result['umbilics'])} / "
            f"{theirs['umbilics']} |")


def main():
    args, runs = sys.argv[1:], 3
    if args[:1] == ["--runs"]:
        runs, args = int(args[1]), args[2:]
    if not os.path.isdir(MESHES):
        print("vs_cgal: ../shared/data is not here; nothing to measure")
        return 0
    if not build_cgal_tool():
        print("vs_cgal: CGAL is not installed (apt-get install libcgal-dev) or the comparator "
              "did not build; nothing to measure")
        return 0
    if not os.path.exists(CLI):
        print(f"vs_cgal: {CLI} is missing; build the project first")
        return 1
    names = args or OFF_MESHES
    print(f"Whole process, median of {runs}, run in turn; ours with its default settings "
          f"(2 threads), CGAL one thread.\n")
    print("| mesh | ours (median s) | CGAL (median s) | ours / CGAL | ridges ours / CGAL "
          "| points per polyline ours / CGAL | umbilics ours / CGAL |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            if name in OTHER_MESHES:
                off = os.path.join(tmp, name + ".off")
                to_off(os.path.join(MESHES, OTHER_MESHES[name]), off)
            else:
                off = os.path.join(MESHES, name + ".off")
            print(compare(name, off, runs, tmp), flush=True)
    print("\nCGAL ridges are its max + min ridge lines (its crest lines are parts of them); "
          "a CGAL polyline point is an edge the ridge crosses.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
