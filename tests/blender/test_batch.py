"""addon/batch.py end to end: renders a small Workbench picture of the ellipsoid from the
checkout and from an unpacked add-on zip, checks the PNG (size, ridge colours present) and the
JSON beside it, and that bad input exits non-zero with a message.

usage: python3 test_batch.py BLENDER ZIP      (run by CTest)
"""
import json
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


def read_png(path):
    """(width, height, rows of (r, g, b) tuples) of an 8-bit RGB or RGBA PNG."""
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
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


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
            # A sphere is umbilic everywhere: nothing to extract.
            r = run_batch(script, ["--polynomial", "x^2+y^2+z^2-1", "--box", "-2", "2", "-2",
                                   "2", "-2", "2", "--out", out])
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("ridges batch: error: nothing extracted", r.stderr)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    BLENDER, ZIP = sys.argv[1], os.path.abspath(sys.argv[2])
    unittest.main(argv=sys.argv[:1], verbosity=2)
