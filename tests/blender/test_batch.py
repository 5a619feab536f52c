"""addon/batch.py end to end: renders a small Workbench picture of the ellipsoid from the
checkout and from an unpacked add-on zip, checks the PNG (size, ridge colours present) and the
JSON beside it, and that bad input exits non-zero with a message.

usage: python3 test_batch.py BLENDER ZIP      (run by CTest)
"""
import importlib.util
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import zipfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BLENDER, ZIP = "blender", ""
ELLIPSOID = ["--polynomial", "x^2/9+y^2/4+z^2-1", "--box", "-3.3", "3.3", "-3.3", "3.3",
             "-3.3", "3.3"]
# The same ellipsoid in a tight box, and with a small sphere far off to one side.
TIGHT_ELLIPSOID = ["--polynomial", "x^2/9+y^2/4+z^2-1", "--box", "-3.2", "3.2", "-2.2", "2.2",
                   "-1.2", "1.2"]
STRAY_ELLIPSOID = ["--polynomial", "(x^2/9+y^2/4+z^2-1)*((x-7)^2+y^2+z^2-0.09)", "--box", "-3.2",
                   "7.5", "-2.2", "2.2", "-1.2", "1.2"]
BATCH = os.path.join(ROOT, "addon", "batch.py")
# The ridge colours (linear RGB), as addon/styles.py has them.
_spec = importlib.util.spec_from_file_location("styles", os.path.join(ROOT, "addon", "styles.py"))
_styles = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_styles)
COLOURS = _styles.COLOURS


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA PNG."""
    width, height, rows = read_rgba(path)
    return width, height, [[p[:3] for p in row] for row in rows]


def read_rgba(path):
    """(width, height, rows of (r, g, b, a) tuples) of an 8-bit RGB or RGBA PNG (a = 255 for
    RGB)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour = header[:4]
    assert depth == 8 and colour in (2, 6), f"unsupported PNG: depth {depth}, colour {colour}"
    channels = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        if channels == 4:
            rows.append([tuple(line[x * 4:x * 4 + 4]) for x in range(width)])
        else:
            rows.append([tuple(line[x * 3:x * 3 + 3]) + (255,) for x in range(width)])
        prev = line
    return width, height, rows


def alpha_box(rows, threshold=0):
    """(left, top, right, bottom), inclusive, of the pixels with alpha above `threshold`."""
    xs, ys = [], []
    for y, row in enumerate(rows):
        hit = [x for x, p in enumerate(row) if p[3] > threshold]
        if hit:
            xs += [hit[0], hit[-1]]
            ys.append(y)
    return min(xs), min(ys), max(xs), max(ys)


def fill_fractions(box, width, height):
    """(the object's larger extent over the frame's shorter side, the larger of its extents
    over the frame's side along them)."""
    w, h = box[2] - box[0] + 1, box[3] - box[1] + 1
    return max(w, h) / min(width, height), max(w / width, h / height)


def write_ellipsoid_off(path, radii, rings=24, segments=48):
    """A closed UV ellipsoid mesh with semi-axes `radii` (x, y, z), poles on z (an OBJ file
    where `path` ends in .obj)."""
    rx, ry, rz = radii
    vertices = [(0.0, 0.0, rz)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            vertices.append((rx * math.sin(theta) * math.cos(phi),
                             ry * math.sin(theta) * math.sin(phi), rz * math.cos(theta)))
    vertices.append((0.0, 0.0, -rz))
    south = len(vertices) - 1

    def ring(i, j):
        return 1 + (i - 1) * segments + j % segments

    faces = [(0, ring(1, j), ring(1, j + 1)) for j in range(segments)]
    for i in range(1, rings - 1):
        for j in range(segments):
            faces += [(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)),
                      (ring(i, j), ring(i + 1, j + 1), ring(i, j + 1))]
    faces += [(ring(rings - 1, j), south, ring(rings - 1, j + 1)) for j in range(segments)]
    with open(path, "w") as f:
        if path.endswith(".obj"):
            f.writelines(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in vertices)
            f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
            return
        f.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        f.writelines(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in vertices)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in faces)


def srgb_bytes(linear):
    """8-bit sRGB of a linear RGB colour (what the Standard view transform writes)."""
    return tuple(round(255 * (12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055))
                 for c in linear)


def run_batch(script, args, cwd=None):
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(["/usr/bin", env.get("PATH", "")])  # Blender's system Python
    env.pop("RIDGES_LIBRARY", None)
    cmd = [BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python", script,
           "--"] + args
    return subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd, timeout=600)


class BatchTest(unittest.TestCase):
    def check_picture(self, script):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "ellipsoid.png")
            r = run_batch(script, ELLIPSOID + ["--out", out, "--width", "160", "--height", "120",
                                               "--engine", "WORKBENCH", "--thickness", "0.006"])
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            width, height, rows = read_png(out)
            self.assertEqual((width, height), (160, 120))
            pixels = [p for row in rows for p in row]
            # The max crest (blue) and the min ridges (red) must both show; hue, not exact
            # values, since the studio light shades them.
            blue = sum(1 for r_, g, b in pixels if b > 90 and b > 1.8 * r_ and b > 1.4 * g)
            red = sum(1 for r_, g, b in pixels if r_ > 90 and r_ > 1.8 * g and r_ > 1.8 * b)
            self.assertGreater(blue, 10, "no max-ridge (blue) pixels")
            self.assertGreater(red, 10, "no min-ridge (red) pixels")
            with open(os.path.join(tmp, "ellipsoid.json")) as f:
                result = json.load(f)
            self.assertEqual(result["format"], "ridges")
            self.assertEqual(len(result["umbilics"]), 4)

    def test_renders_from_the_checkout(self):
        self.check_picture(os.path.join(ROOT, "addon", "batch.py"))

    def test_renders_from_an_unpacked_addon(self):
        with tempfile.TemporaryDirectory() as tmp:
            with zipfile.ZipFile(ZIP) as z:
                z.extractall(tmp)
            self.check_picture(os.path.join(tmp, "ridges", "batch.py"))

    def test_turntable_writes_numbered_frames(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "turn.png")
            r = run_batch(os.path.join(ROOT, "addon", "batch.py"),
                          ELLIPSOID + ["--out", out, "--width", "64", "--height", "48",
                                       "--turntable", "3"])
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            frames = [os.path.join(tmp, f"turn_{i:04d}.png") for i in (1, 2, 3)]
            pictures = [read_png(f) for f in frames]
            self.assertTrue(all(p[:2] == (64, 48) for p in pictures))
            self.assertNotEqual(pictures[0][2], pictures[1][2], "the camera did not move")

    def test_bad_input_exits_non_zero(self):
        script = os.path.join(ROOT, "addon", "batch.py")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "x.png")
            r = run_batch(script, ["/nonexistent/mesh.obj", "--out", out])
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("ridges batch: error: input not found: /nonexistent/mesh.obj", r.stderr)
            r = run_batch(script, ELLIPSOID + ["--out", out, "--no-such-option"])
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("unrecognized arguments: --no-such-option", r.stderr)
            self.assertFalse(os.path.exists(out))

    def test_a_surface_without_ridges_is_rendered_and_says_why(self):
        # A sphere is umbilic everywhere: no ridges, which is its answer, not an error; the
        # picture shows the sphere (it exited 1 without one until session 23).
        script = os.path.join(ROOT, "addon", "batch.py")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "sphere.png")
            r = run_batch(script, ["--polynomial", "x^2+y^2+z^2-1", "--box", "-2", "2", "-2",
                                   "2", "-2", "2", "--out", out, "--width", "64", "--height",
                                   "48", "--legend"])
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            self.assertIn("ridges batch: no ridges and no umbilics (non-generic surface", r.stdout)
            width, height, rows = read_png(out)
            self.assertEqual((width, height), (64, 48))
            self.assertNotEqual(rows[24][32], rows[2][2], "no sphere in the middle")


class FigureTest(unittest.TestCase):
    """Framing, --up auto, --transparent and --legend, measured from the pictures."""

    def render(self, tmp, name, args, size=(200, 150)):
        out = os.path.join(tmp, name + ".png")
        r = run_batch(BATCH, args + ["--out", out, "--width", str(size[0]), "--height",
                                     str(size[1]), "--transparent"])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        width, height, rows = read_rgba(out)
        self.assertEqual((width, height), size)
        return rows, r.stdout

    def test_the_largest_part_fills_the_frame_and_strays_do_not_shrink_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            alone, _ = self.render(tmp, "alone", TIGHT_ELLIPSOID)
            stray, out = self.render(tmp, "stray", STRAY_ELLIPSOID)
        self.assertIn("framed on", out)
        boxes = [alpha_box(alone), alpha_box(stray)]
        for rows, box in zip((alone, stray), boxes):
            across_shorter, along = fill_fractions(box, 200, 150)
            self.assertGreaterEqual(across_shorter, 0.8, box)
            self.assertGreaterEqual(along, 0.8, box)
            # Transparent: the corners are empty.
            for x, y in ((0, 0), (199, 0), (0, 149), (199, 149)):
                self.assertEqual(rows[y][x][3], 0, (x, y))
        sizes = [(b[2] - b[0], b[3] - b[1]) for b in boxes]
        self.assertLessEqual(abs(sizes[0][0] - sizes[1][0]), 4, sizes)
        self.assertLessEqual(abs(sizes[0][1] - sizes[1][1]), 4, sizes)

    def test_up_auto_stands_a_y_up_mesh(self):
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "statue.off")
            write_ellipsoid_off(mesh, (0.6, 1.5, 0.9))  # longest along y, as a y-up scan
            standing, out = self.render(tmp, "auto", [mesh])
            self.assertIn("up y (longest side)", out)
            lying, _ = self.render(tmp, "z", [mesh, "--up", "z"])
        left, top, right, bottom = alpha_box(standing)
        self.assertGreater(bottom - top, 1.4 * (right - left), "auto: not standing")
        left, top, right, bottom = alpha_box(lying)
        self.assertGreater(right - left, bottom - top, "--up z: not lying")

    def test_up_auto_keeps_an_obj_y_up(self):
        # OBJ files are y-up (Blender's, Maya's and Houdini's exports): Blender's Suzanne, wider
        # (ears) than tall, lay on its side by the longest-side rule (a new user's trial).
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "wide.obj")
            write_ellipsoid_off(mesh, (1.5, 0.9, 0.6))  # longest along x, up y
            wide, out = self.render(tmp, "auto", [mesh])
            self.assertIn("up y (OBJ)", out)
        left, top, right, bottom = alpha_box(wide)
        self.assertGreater(right - left, 1.2 * (bottom - top), "auto: not wide as exported")

    def test_legend_shows_each_shown_type_in_its_colour(self):
        args = ELLIPSOID + ["--thickness", "0.006", "--types", "max-crest,min-crest,min-elliptic"]
        with tempfile.TemporaryDirectory() as tmp:
            plain, _ = self.render(tmp, "plain", args)
            keyed, out = self.render(tmp, "keyed", args + ["--legend"])
        shown = out.split("legend: ", 1)[1].split(";", 1)[0].split(", ")
        self.assertIn("max crest", shown)
        self.assertNotIn("max elliptic", shown)

        def count(rows, rgb):
            return sum(1 for row in rows for p in row
                       if p[3] == 255 and all(abs(a - b) <= 3 for a, b in zip(p, rgb)))

        for label in shown:
            key = "umbilics" if label == "umbilic" else label.replace(" ", "-")
            rgb = srgb_bytes(COLOURS[key])
            self.assertGreater(count(keyed, rgb) - count(plain, rgb), 30, label)


if __name__ == "__main__":
    BLENDER, ZIP = sys.argv[1], os.path.abspath(sys.argv[2])
    unittest.main(argv=sys.argv[:1], verbosity=2)
