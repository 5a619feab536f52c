"""End-to-end tests of the `ridges` command line: output format, exit codes, messages."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest

CLI = os.environ.get("RIDGES_CLI", "build/bin/ridges")
LIBRARY = os.environ.get("RIDGES_LIBRARY", "build/lib/libridges.so")
SPHERE = ["--polynomial", "x^2+y^2+z^2-4", "--box", "-3", "3", "-3", "3", "-3", "3"]


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)


class ProbeTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.points = os.path.join(self.tmp.name, "points.txt")
        with open(self.points, "w") as f:
            f.write("# a comment\n0.1 0.2 2.5\n\n-1 1 0.5\n")

    def tearDown(self):
        self.tmp.cleanup()

    def test_sphere_prints_every_field_per_point(self):
        r = run("probe", *SPHERE, "--points", self.points)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = json.loads(r.stdout)
        self.assertEqual(len(out), 2)
        keys = ["position", "normal", "k1", "k2", "t1", "t2", "phi1", "phi2", "P1", "P2", "b", "c"]
        for p in out:
            self.assertEqual(list(p.keys()), keys)
            self.assertAlmostEqual(math.dist(p["position"], [0, 0, 0]), 2.0, places=12)
            self.assertAlmostEqual(p["k1"], 0.5, places=12)
            self.assertAlmostEqual(p["k2"], 0.5, places=12)
            self.assertEqual(len(p["b"]), 4)
            self.assertEqual(len(p["c"]), 5)
            # interior normal points to the centre
            d = sum(n * x for n, x in zip(p["normal"], p["position"]))
            self.assertAlmostEqual(d, -2.0, places=12)

    def test_interior_above_negates_curvatures(self):
        r = run("probe", *SPHERE, "--interior", "above", "--points", self.points)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(json.loads(r.stdout)[0]["k1"], -0.5, places=12)

    def test_iso_selects_another_level(self):
        r = run("probe", *SPHERE, "--iso", "-3", "--points", self.points)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertAlmostEqual(json.loads(r.stdout)[0]["k1"], 1.0, places=12)

    def test_bspline_model_file(self):
        model = os.path.join(self.tmp.name, "cube.rbs")
        # f = x on [0,1]^3 as a cubic: coefficients are the Greville abscissae (0, 1/3, 2/3, 1).
        with open(model, "w") as f:
            f.write("ridges-bspline 1\ndegree 3 3 3\ninterior above\n")
            for axis in "xyz":
                f.write(f"knots {axis} 0 0 0 0 1 1 1 1\n")
            f.write("coefficients 4 4 4\n")
            f.write(" ".join(str(i / 3) for _ in range(16) for i in range(4)) + "\n")
        pts = os.path.join(self.tmp.name, "p.txt")
        with open(pts, "w") as f:
            f.write("0.2 0.5 0.5\n")
        r = run("probe", model, "--iso", "0.5", "--points", pts)
        self.assertEqual(r.returncode, 0, r.stderr)
        p = json.loads(r.stdout)[0]
        self.assertAlmostEqual(p["position"][0], 0.5, places=12)
        self.assertAlmostEqual(p["normal"][0], 1.0, places=12)  # interior f > 0.5 lies at +x
        self.assertAlmostEqual(p["k1"], 0.0, places=12)


class BadInputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.points = os.path.join(self.tmp.name, "points.txt")
        with open(self.points, "w") as f:
            f.write("0.1 0.2 2.5\n")

    def tearDown(self):
        self.tmp.cleanup()

    def assertFails(self, args, message):
        r = run(*args)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(message, r.stderr)
        self.assertEqual(r.stdout.strip(), "")

    def test_polynomial_that_does_not_parse_says_where(self):
        self.assertFails(["probe", "--polynomial", "x^2+*y", "--box", "-1", "1", "-1", "1", "-1", "1",
                          "--points", self.points], "column 5")

    def test_box_of_zero_size(self):
        self.assertFails(["probe", "--polynomial", "x^2+y^2+z^2-1", "--box", "-1", "1", "2", "2",
                          "-1", "1", "--points", self.points], "zero or negative size along y")

    def test_polynomial_degree_out_of_range(self):
        self.assertFails(["probe", "--polynomial", "x^9-1", "--box", "-1", "1", "-1", "1", "-1", "1",
                          "--points", self.points], "degree 9")

    def test_file_that_is_not_a_model(self):
        bad = os.path.join(self.tmp.name, "bad.rbs")
        with open(bad, "w") as f:
            f.write("solid cube\n")
        self.assertFails(["probe", bad, "--points", self.points], "not a Ridges B-spline model")

    def test_missing_and_unsupported_files(self):
        self.assertFails(["probe", "/nonexistent.rbs", "--points", self.points], "no such file")
        self.assertFails(["probe", self.points, "--points", self.points], "unsupported file type")

    def test_point_that_does_not_project(self):
        with open(self.points, "w") as f:
            f.write("0.1 0.2 2.5\n0 0 0\n")
        self.assertFails(["probe", *SPHERE, "--points", self.points], "point 2")

    def test_malformed_points_file(self):
        with open(self.points, "w") as f:
            f.write("0.1 0.2\n")
        self.assertFails(["probe", *SPHERE, "--points", self.points], ":1: expected three")

    def test_no_source_and_two_sources(self):
        self.assertFails(["probe", "--points", self.points], "exactly one source")
        self.assertFails(["probe", "a.rbs", *SPHERE, "--points", self.points], "exactly one source")

    def test_bad_interior_value(self):
        r = run("probe", *SPHERE, "--interior", "inside", "--points", self.points)
        self.assertNotEqual(r.returncode, 0)


ELLIPSOID = ["--polynomial", "x^2/9+y^2/4+z^2-1", "--box", "-3.5", "3.5", "-2.5", "2.5", "-1.5", "1.5"]


class ExtractTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def test_result_json_vtk_and_obj(self):
        r = run("extract", *ELLIPSOID, "-o", self.path("r.json"), "--vtk", self.path("r.vtk"),
                "--obj", self.path("r.obj"))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("r.json")) as f:
            d = json.load(f)
        self.assertEqual(d["format"], "ridges")
        self.assertEqual(d["version"], 1)
        for key in ["source", "parameters", "ridges", "umbilics", "stats"]:
            self.assertIn(key, d)
        self.assertEqual(len(d["umbilics"]), 4)
        self.assertEqual(len(d["ridges"]), 6)
        for ridge in d["ridges"]:
            n = len(ridge["points"])
            for key in ["class", "k1", "k2", "residual"]:
                self.assertEqual(len(ridge[key]), n)
            self.assertIn(ridge["curvature"], ["max", "min"])
            self.assertTrue(set(ridge["class"]) <= {"crest", "elliptic", "hyperbolic"})
            self.assertEqual(len(ridge["ends"]), 2)
            self.assertGreater(ridge["length"], 0)
            self.assertLessEqual(max(ridge["residual"]), 1e-6)
        for u in d["umbilics"]:
            self.assertEqual(u["kind"], "lemon")
            self.assertEqual(u["ridges"], 1)
        s = d["stats"]
        self.assertGreater(s["seconds"], 0)
        self.assertIn("tracing", s["stages"])
        self.assertGreater(s["threads"], 0)
        points = sum(len(r["points"]) for r in d["ridges"])
        with open(self.path("r.vtk")) as f:
            vtk = f.read()
        self.assertIn(f"POINTS {points} double", vtk)
        self.assertIn(f"POINT_DATA {points}", vtk)
        with open(self.path("r.obj")) as f:
            obj = f.read().splitlines()
        self.assertEqual(sum(1 for l in obj if l.startswith("v ")), points)
        self.assertEqual(sum(1 for l in obj if l.startswith("l ")), 6)

    def test_surface_mesh_is_the_closed_isosurface(self):
        r = run("extract", *ELLIPSOID, "-o", self.path("r.json"), "--surface-mesh", self.path("s.ply"))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("s.ply")) as f:
            lines = f.read().splitlines()
        end = lines.index("end_header")
        nv = int(next(l for l in lines if l.startswith("element vertex")).split()[-1])
        nf = int(next(l for l in lines if l.startswith("element face")).split()[-1])
        for line in lines[end + 1:end + 1 + nv]:
            x, y, z = map(float, line.split())
            self.assertLess(abs(x * x / 9 + y * y / 4 + z * z - 1), 1e-6)
        self.assertEqual(nv - 3 * nf // 2 + nf, 2)  # Euler characteristic of a sphere

    def test_curvature_choice(self):
        r = run("extract", *ELLIPSOID, "--curvatures", "max", "-o", self.path("r.json"))
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("r.json")) as f:
            d = json.load(f)
        self.assertEqual({x["curvature"] for x in d["ridges"]}, {"max"})

    def test_unwritable_output_fails_before_the_work(self):
        r = run("extract", *ELLIPSOID, "-o", "/nonexistent-folder/r.json")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("does not exist", r.stderr)
        self.assertNotIn("umbilics in", r.stderr)

    def test_isovalue_outside_the_field(self):
        r = run("extract", *ELLIPSOID, "--iso", "1000", "-o", self.path("r.json"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no surface at this isovalue", r.stderr)
        self.assertFalse(os.path.exists(self.path("r.json")))

    def test_non_generic_sphere_is_noted(self):
        r = run("extract", "--polynomial", "x^2+y^2+z^2-1", "--box", "-2", "2", "-2", "2", "-2", "2",
                "-o", self.path("r.json"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("non-generic", r.stderr)
        with open(self.path("r.json")) as f:
            self.assertTrue(json.load(f)["stats"]["non_generic"])


# An octahedron: a closed mesh small enough to write by hand, in each text format.
OCTAHEDRON_V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
OCTAHEDRON_F = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5),
                (0, 3, 5)]


def octahedron(kind):
    v, f = OCTAHEDRON_V, OCTAHEDRON_F
    if kind == "off":
        return ("OFF\n%d %d 0\n" % (len(v), len(f)) + "".join("%g %g %g\n" % p for p in v)
                + "".join("3 %d %d %d\n" % t for t in f)).encode()
    header = ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
              "property float z\nelement face %d\nproperty list uchar int vertex_indices\n"
              "end_header\n") % ("ascii" if kind == "ply" else "binary_little_endian",
                                 len(v), len(f))
    if kind == "ply":
        return (header + "".join("%g %g %g\n" % p for p in v)
                + "".join("3 %d %d %d\n" % t for t in f)).encode()
    import struct
    body = b"".join(struct.pack("<3f", *p) for p in v)
    body += b"".join(struct.pack("<B3i", 3, *t) for t in f)
    return header.encode() + body


def tiny_nifti(n=6):
    """A NIfTI-1 single file (.nii) of n^3 float32 samples of a Gaussian blob."""
    import struct
    values = [math.exp(-((i - 2.5) ** 2 + (j - 2.5) ** 2 + (k - 2.5) ** 2) / 4)
              for k in range(n) for j in range(n) for i in range(n)]
    hdr = bytearray(348)
    struct.pack_into("<i", hdr, 0, 348)
    struct.pack_into("<8h", hdr, 40, 3, n, n, n, 1, 1, 1, 1)   # dim
    struct.pack_into("<hh", hdr, 70, 16, 32)                    # float32, 32 bits
    struct.pack_into("<8f", hdr, 76, 1, 1, 1, 1, 0, 0, 0, 0)    # pixdim
    struct.pack_into("<f", hdr, 108, 352)                       # vox_offset
    hdr[344:348] = b"n+1\0"
    return bytes(hdr) + b"\0\0\0\0" + b"".join(struct.pack("<f", v) for v in values)


class HostileInputTest(unittest.TestCase):
    """Input that crashed, hung or silently misled the tool (issue 13): each runs in a child
    process with a time limit, so a regression fails its test instead of the suite."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, data):
        path = os.path.join(self.tmp.name, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def assertRefused(self, args, message):
        r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60)
        self.assertGreater(r.returncode, 0, f"exit {r.returncode} (a signal is negative)")
        self.assertIn("ridges: error:", r.stderr)
        self.assertIn(message, r.stderr)

    def test_the_intact_meshes_read(self):
        for kind in ("off", "ply", "bply"):
            path = self.write("whole." + ("ply" if kind == "bply" else kind), octahedron(kind))
            r = run("extract", path, "-o", os.path.join(self.tmp.name, "r.json"))
            self.assertEqual(r.returncode, 0, kind + ": " + r.stderr)

    def test_what_the_confidence_filter_drops_is_said(self):
        path = self.write("octahedron.off", octahedron("off"))
        out = os.path.join(self.tmp.name, "r.json")
        r = run("extract", path, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        hidden = json.load(open(out))["stats"]["below_confidence"]
        self.assertGreater(hidden["ridges"], 0)  # a polyhedron's flat faces give weak ridges
        self.assertIn(f"{hidden['ridges']} ridges and {hidden['umbilics']} umbilics below "
                      "--min-confidence 0.5 are not in the output", r.stderr)
        r = run("extract", path, "-o", out, "--min-confidence", "0")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("below --min-confidence", r.stderr)

    def test_memory_budget_refuses_up_front(self):
        # --max-memory bounds every source's plan: a mesh, a point cloud and a raw volume that
        # fit this machine are refused under a tiny budget, at once, naming the option.
        mesh = self.write("octahedron.off", octahedron("off"))
        points = self.write("points.xyz", "".join(
            f"{math.cos(i):.6f} {math.sin(i):.6f} {((i % 13) - 6) / 6:.6f}\n"
            for i in range(400)).encode())
        raw = self.write("cube.raw", bytes(64 ** 3))
        out = os.path.join(self.tmp.name, "r.json")
        for args in ([mesh], [points], [raw, "--raw-size", "64", "64", "64", "--raw-type",
                                          "uint8"]):
            start = time.perf_counter()
            self.assertRefused(["extract", *args, "--max-memory", "1e-6", "-o", out],
                               "more than the memory budget (--max-memory")
            self.assertLess(time.perf_counter() - start, 10, args[0])
        self.assertRefused(["extract", mesh, "--max-memory", "-1", "-o", out], "max_memory = -1")

    def test_a_ply_without_faces_is_a_point_cloud(self):
        # assimp's validation step refuses meshes without faces: it must not be used.
        n = 300
        pts = []
        for i in range(n):
            t, p = math.acos(1 - 2 * (i + 0.5) / n), math.pi * (1 + 5 ** 0.5) * i
            pts.append((math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)))
        ply = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n" % n) + "".join("%f %f %f\n" % q for q in pts)
        path = self.write("cloud.ply", ply.encode())
        r = run("convert", path, os.path.join(self.tmp.name, "cloud.vdb"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("point cloud", r.stderr)

    def test_truncated_meshes_end_cleanly(self):
        # Before: assimp aborted (OFF, ASCII PLY) or crashed (binary PLY) in post-processing.
        # Cut anywhere, a file is read (what is left of it) or refused, never a signal.
        for kind in ("off", "ply", "bply"):
            data = octahedron(kind)
            for end in range(8, len(data), 9):
                path = self.write("cut." + ("ply" if kind == "bply" else kind), data[:end])
                r = subprocess.run([CLI, "extract", path, "--resolution", "16", "-o",
                                    os.path.join(self.tmp.name, "r.json")],
                                   capture_output=True, text=True, timeout=60)
                self.assertGreaterEqual(r.returncode, 0, f"{kind} cut at {end}: signal")
                if r.returncode != 0:
                    self.assertIn("ridges: error:", r.stderr, f"{kind} cut at {end}")

    def test_truncated_vdb_is_refused_at_once(self):
        # Before: OpenVDB read on past the end of a cut file and looped over counts it never
        # read (a 303-byte cut: 17 GB and 75 s before its own error). Cut anywhere, the file is
        # refused at once as cut short.
        whole = os.path.join(self.tmp.name, "whole.vdb")
        r = run("convert", self.write("o.off", octahedron("off")), whole)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(whole, "rb") as f:
            data = f.read()
        cuts = list(range(0, 420, 7)) + list(range(420, len(data), max(1, len(data) // 12)))
        for end in cuts:
            start = time.perf_counter()
            self.assertRefused(["extract", self.write("cut.vdb", data[:end]), "-o",
                                os.path.join(self.tmp.name, "r.json")], "cut short")
            self.assertLess(time.perf_counter() - start, 10, f"cut at {end}")

    def test_broken_ply_headers_and_bodies_are_refused(self):
        # Before: assimp's PLY reader looped forever on both.
        data = octahedron("ply")
        cut = self.write("header.ply", data[:data.index(b"end_header") - 5])
        self.assertRefused(["extract", cut, "-o", os.path.join(self.tmp.name, "r.json")],
                           "does not end")
        flipped = bytearray(data)
        flipped[data.index(b"end_header") + 14] ^= 0x40
        path = self.write("flipped.ply", bytes(flipped))
        self.assertRefused(["extract", path, "-o", os.path.join(self.tmp.name, "r.json")],
                           "not a number")

    def test_vertices_that_are_not_finite_are_refused(self):
        # Before: assimp's text parsers read "nan" as another number, and a tetrahedron with a
        # vertex at (0, nan, 0) gave 83 ridges of some other shape.
        faces = [(1, 3, 2), (1, 2, 4), (1, 4, 3), (2, 3, 4)]
        for bad in ("nan", "inf", "-inf", "NaN"):
            corners = [(0, 0, 0), (1, 0, 0), (0, bad, 0), (0, 0, 1)]
            obj = "".join(f"v {x} {y} {z}\n" for x, y, z in corners)
            obj += "".join(f"f {a} {b} {c}\n" for a, b, c in faces)
            stl = "solid t\n" + "".join(
                "facet normal 0 0 0\nouter loop\n" +
                "".join("vertex {} {} {}\n".format(*corners[i - 1]) for i in f) +
                "endloop\nendfacet\n" for f in faces) + "endsolid t\n"
            ply = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 4\n"
                   "property list uchar int vertex_indices\nend_header\n" +
                   "".join(f"{x} {y} {z}\n" for x, y, z in corners) +
                   "".join(f"3 {a - 1} {b - 1} {c - 1}\n" for a, b, c in faces))
            for name, text in (("t.obj", obj), ("t.stl", stl), ("t.ply", ply)):
                path = self.write(name, text.encode())
                self.assertRefused(["extract", path, "-o", os.path.join(self.tmp.name, "r.json")],
                                   "finite number")
        # The same shapes with finite numbers read, and so does a binary STL whose 80-byte
        # header starts with "solid" (as some exporters write it).
        import struct
        corners = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
        binary = b"solid binary".ljust(80, b" ") + struct.pack("<I", len(faces)) + b"".join(
            struct.pack("<12fH", 0, 0, 0, *[c for i in f for c in corners[i - 1]], 0)
            for f in faces)
        obj = "".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "# a comment\n" + \
            "".join(f"f {a} {b} {c}\n" for a, b, c in faces)
        for name, data in (("b.stl", binary), ("b.obj", obj.encode())):
            r = run("extract", self.write(name, data), "-o", os.path.join(self.tmp.name, "r.json"))
            self.assertEqual(r.returncode, 0, name + ": " + r.stderr)

    def test_deeply_nested_polynomials_are_refused(self):
        # Before: the recursive parser overflowed the stack.
        for text in ("(" * 30000 + "x" + ")" * 30000, "-" * 60000 + "x"):
            self.assertRefused(["extract", "--polynomial", text, "--box", "-1", "1", "-1", "1",
                                "-1", "1", "-o", os.path.join(self.tmp.name, "r.json")], "nested")

    def test_high_degree_polynomials_are_refused_before_expansion(self):
        # Before: 17 s for the first, no end for the second.
        for text in ("(x+y+z+1)^64", "((x+y+z+1)^64)^64"):
            self.assertRefused(["extract", "--polynomial", text, "--box", "-1", "1", "-1", "1",
                                "-1", "1", "-o", os.path.join(self.tmp.name, "r.json")],
                               "degree 64")

    def test_raw_sizes_that_wrap_around_are_refused(self):
        # Before: the product wrapped to 0, matched the empty file, and the reader crashed.
        path = self.write("empty.raw", b"")
        size = ["--raw-size", "4194304", "4194304", "1048576", "--raw-type", "uint8"]
        self.assertRefused(["extract", path, *size, "-o", os.path.join(self.tmp.name, "r.json")],
                           "too large")
        self.assertRefused(["convert", path, *size, os.path.join(self.tmp.name, "out.vdb")],
                           "too large")

    def test_steps_without_bound_are_refused(self):
        # Before: --max-step 1e-12 and --seed-spacing 1e-9 ran until memory ran out.
        for option, value in (("--max-step", "1e-12"), ("--seed-spacing", "1e-9"),
                              ("--tolerance", "1e-300"), ("--max-step", "100")):
            self.assertRefused(["extract", *SPHERE, option, value,
                                "-o", os.path.join(self.tmp.name, "r.json")], option[2:].replace("-", "_"))

    def test_truncated_nifti_is_refused(self):
        # Before: nifticlib only warned and the missing samples read as 0.
        whole = tiny_nifti()
        r = run("convert", self.write("whole.nii", whole), os.path.join(self.tmp.name, "w.vdb"))
        self.assertEqual(r.returncode, 0, r.stderr)
        cut = self.write("cut.nii", whole[:len(whole) - 300])
        self.assertRefused(["convert", cut, os.path.join(self.tmp.name, "c.vdb")], "truncated")

    def test_volumes_too_large_for_memory_are_refused_before_reading(self):
        # Before: a 1500^3 NRRD was read in full (30 GB on a 24 GB machine). The header says
        # 4000^3 floats: refused from the header alone, the (absent) data never read.
        header = self.write("huge.nhdr", b"NRRD0004\ntype: float\ndimension: 3\n"
                            b"sizes: 4000 4000 4000\nendian: little\nencoding: raw\n"
                            b"data file: huge.raw\n")
        self.write("huge.raw", b"")
        self.assertRefused(["convert", header, os.path.join(self.tmp.name, "h.vdb")],
                           "crop or downsample")
        self.assertRefused(["convert", self.write("huge.raw", b""), "--raw-size", "4000", "4000",
                            "4000", "--raw-type", "uint8", os.path.join(self.tmp.name, "r.vdb")],
                           "bytes, but")

    def test_probe_points_that_do_not_parse_are_errors(self):
        # Before: the line was skipped and the output no longer lined up with the input.
        points = self.write("p.txt", b"0 0 2\nnan 0 2\n0 2 0\n")
        self.assertRefused(["probe", *SPHERE, "--points", points], "p.txt:2:")

    def test_outputs_that_clash_or_misuse_stdout_are_refused(self):
        out = os.path.join(self.tmp.name, "r.json")
        self.assertRefused(["extract", *SPHERE, "-o", out, "--vtk", out], "the same file")
        self.assertRefused(["extract", *SPHERE, "--vtk", "-"], "only -o writes to standard output")
        self.assertFalse(os.path.exists("-"))
        r = run("extract", "--polynomial", "x^2/4+y^2+z^2-1", "--box", "-3", "3", "-2", "2", "-2",
                "2", "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.listdir(self.tmp.name), ["r.json"])  # no temporary left behind

    def test_options_that_were_silently_ignored_are_refused(self):
        out = os.path.join(self.tmp.name, "r.json")
        self.assertRefused(["extract", "--polynomial", "", "--box", "-1", "1", "-1", "1", "-1", "1",
                            "-o", out], "--polynomial is empty")
        mesh = self.write("m.off", octahedron("off"))
        self.assertRefused(["extract", mesh, "--grid", "density", "-o", out], "--grid applies")
        self.assertRefused(["extract", *SPHERE, "--threads", "10000", "-o", out], "threads")
        self.assertRefused(["extract", mesh, "--smoothing", "-5", "-o", out], "smoothing")

    def test_degenerate_point_clouds_are_refused_clearly(self):
        # Before: 4 points gave an empty VDB and exit 0; duplicated points "needed inf GB".
        few = self.write("few.xyz", b"0 0 0\n1 0 0\n0 1 0\n0 0 1\n")
        self.assertRefused(["convert", few, os.path.join(self.tmp.name, "few.vdb")], "no surface")
        same = self.write("same.xyz", b"1 2 3\n" * 10)
        self.assertRefused(["convert", same, os.path.join(self.tmp.name, "same.vdb")], "coincide")
        pairs = self.write("pairs.xyz", b"".join(b"%d 0 0\n%d 0 0\n" % (i % 7, i % 7)
                                                 for i in range(4)))
        r = subprocess.run([CLI, "convert", pairs, os.path.join(self.tmp.name, "pairs.vdb")],
                           capture_output=True, text=True, timeout=60)
        self.assertNotIn("inf GB", r.stderr)


class OpenVdbModuleTest(unittest.TestCase):
    """OpenVDB's code is in libridges_vdb.so, loaded only for the sources that need it (it costs
    every process about 45 ms to load): src/plugin/vdb_plugin.hpp."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.mesh = os.path.join(self.tmp.name, "octahedron.off")
        with open(self.mesh, "wb") as f:
            f.write(octahedron("off"))
        self.out = os.path.join(self.tmp.name, "r.json")

    def tearDown(self):
        self.tmp.cleanup()

    def extract(self, source, **env):
        return subprocess.run([CLI, "extract", *source, "-o", self.out], capture_output=True,
                              text=True, timeout=120, env=dict(os.environ, **env))

    def test_openvdb_is_loaded_only_for_sources_that_need_it(self):
        # LD_DEBUG=files: the loader says on stderr which objects it maps.
        r = self.extract(SPHERE, LD_DEBUG="files")
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        self.assertNotIn("libopenvdb", r.stderr)
        self.assertNotIn("libridges_vdb", r.stderr)
        r = self.extract([self.mesh], LD_DEBUG="files")
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        self.assertIn("libridges_vdb.so", r.stderr)
        self.assertIn("libopenvdb", r.stderr)

    def test_a_missing_module_is_a_clear_error_and_the_rest_still_works(self):
        missing = os.path.join(self.tmp.name, "nowhere", "libridges_vdb.so")
        r = self.extract([self.mesh], RIDGES_VDB_PLUGIN=missing)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("the OpenVDB readers (libridges_vdb.so) could not be loaded", r.stderr)
        self.assertIn(missing + ": cannot open shared object file", r.stderr)
        self.assertFalse(os.path.exists(self.out))
        # A polynomial's surface mesh needs the module too: refused before the extraction.
        r = self.extract([*SPHERE, "--surface-mesh", os.path.join(self.tmp.name, "s.ply")],
                         RIDGES_VDB_PLUGIN=missing)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("--surface-mesh", r.stderr)
        self.assertNotIn("ridges (", r.stderr)  # no extraction ran
        self.assertFalse(os.path.exists(self.out))
        r = self.extract(SPHERE, RIDGES_VDB_PLUGIN=missing)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.out) as f:
            self.assertEqual(json.load(f)["source"]["kind"], "polynomial")

    def test_the_module_is_found_through_path_and_links_from_any_folder(self):
        # From PATH the executable's name is only "ridges", and a link sits elsewhere: the module
        # is looked for beside the real executable whatever the working directory.
        link_dir = os.path.join(self.tmp.name, "links")
        os.mkdir(link_dir)
        os.symlink(os.path.abspath(CLI), os.path.join(link_dir, "ridges"))
        env = dict(os.environ, PATH=link_dir + os.pathsep + os.environ.get("PATH", ""))
        r = subprocess.run(["ridges", "extract", self.mesh, "-o", self.out], capture_output=True,
                           text=True, timeout=120, env=env, cwd="/")
        self.assertEqual(r.returncode, 0, r.stderr)
        # The library by a relative path, then another working directory: the same.
        script = (
            "import ctypes, os, sys\n"
            "lib = ctypes.CDLL(sys.argv[1]); os.chdir('/')\n"
            "xyz = (ctypes.c_float * 18)(*%r)\n"
            "tri = (ctypes.c_int * 24)(*%r)\n"
            "job = ctypes.c_void_p()\n"
            "lib.ridges_job_start_mesh.argtypes = [ctypes.c_void_p, ctypes.c_size_t,"
            " ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_void_p,"
            " ctypes.POINTER(ctypes.c_void_p)]\n"
            "for f in ('ridges_job_wait', 'ridges_job_error', 'ridges_job_free'):\n"
            "    getattr(lib, f).argtypes = [ctypes.c_void_p]\n"
            "lib.ridges_job_error.restype = ctypes.c_char_p\n"
            "assert lib.ridges_job_start_mesh(xyz, 6, tri, 8, None, None, ctypes.byref(job)) == 0\n"
            "state = lib.ridges_job_wait(job)\n"
            "print(state, lib.ridges_job_error(job).decode())\n") % (
                [c for p in OCTAHEDRON_V for c in p], [i for t in OCTAHEDRON_F for i in t])
        library = os.path.relpath(os.path.abspath(LIBRARY))
        r = subprocess.run([sys.executable, "-c", script, library], capture_output=True, text=True,
                           timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("could not be loaded", r.stdout)


class LibraryTest(unittest.TestCase):
    def test_only_the_c_abi_is_exported(self):
        r = subprocess.run(["nm", "-D", "--defined-only", LIBRARY], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        names = [line.split()[-1] for line in r.stdout.splitlines() if line.strip()]
        self.assertTrue(names)
        self.assertEqual([n for n in names if not n.startswith("ridges_")], [])

    def test_the_openvdb_module_exports_only_its_table(self):
        module = os.path.join(os.path.dirname(LIBRARY), "libridges_vdb.so")
        r = subprocess.run(["nm", "-D", "--defined-only", module], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        names = [line.split()[-1] for line in r.stdout.splitlines() if line.strip()]
        self.assertEqual(names, ["ridges_vdb_plugin_table"])

    def test_loads_with_ctypes(self):
        import ctypes
        lib = ctypes.CDLL(LIBRARY)
        lib.ridges_abi_version.restype = ctypes.c_int
        header = os.path.join(os.path.dirname(__file__), "..", "..", "native", "include",
                              "ridges", "ridges.h")
        with open(header) as f:
            version = int(re.search(r"#define RIDGES_ABI_VERSION (\d+)", f.read()).group(1))
        self.assertEqual(lib.ridges_abi_version(), version)


if __name__ == "__main__":
    unittest.main()
