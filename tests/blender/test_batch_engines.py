"""addon/batch.py's exposure: a small transparent picture of the ellipsoid in Workbench, Eevee and
Cycles (denoising off, few samples), whose grey surface pixels must average 0.35-0.75 of white
with under 2 % clipped, and whose background is the same light grey in every engine.

usage: python3 test_batch_engines.py BLENDER      (run by CTest)
"""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_batch  # noqa: E402  (PNG reading and running the batch script)

SAMPLES = {"WORKBENCH": 1, "EEVEE": 4, "CYCLES": 8}


def grey_levels(rows):
    """Values (0..1) of the opaque, unsaturated pixels: the surface, not the coloured ridges."""
    return [sum(p[:3]) / 765 for row in rows for p in row
            if p[3] == 255 and max(p[:3]) - min(p[:3]) < 12]


class EngineExposureTest(unittest.TestCase):
    def render(self, engine, tmp, transparent=True):
        out = os.path.join(tmp, f"{engine}{'' if transparent else '-opaque'}.png")
        r = test_batch.run_batch(test_batch.BATCH, test_batch.TIGHT_ELLIPSOID + [
            "--out", out, "--width", "160", "--height", "120", "--engine", engine,
            "--samples", str(SAMPLES[engine])] + (["--transparent"] if transparent else []))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return test_batch.read_rgba(out)[2]

    def test_the_surface_is_grey_in_every_engine(self):
        backgrounds = {}
        with tempfile.TemporaryDirectory() as tmp:
            for engine in SAMPLES:
                with self.subTest(engine=engine):
                    grey = grey_levels(self.render(engine, tmp))
                    self.assertGreater(len(grey), 3000, "too few surface pixels")
                    mean = sum(grey) / len(grey)
                    clipped = sum(1 for v in grey if v >= 250 / 255) / len(grey)
                    print(f"{engine}: surface mean {mean:.3f}, clipped {100 * clipped:.2f} %",
                          flush=True)
                    self.assertTrue(0.35 <= mean <= 0.75, f"{engine}: mean {mean:.3f}")
                    self.assertLess(clipped, 0.02, engine)
                    backgrounds[engine] = self.render(engine, tmp, transparent=False)[0][0]
        values = [sum(p[:3]) / 3 for p in backgrounds.values()]
        self.assertLess(max(values) - min(values), 6, backgrounds)


if __name__ == "__main__":
    test_batch.BLENDER = sys.argv[1]
    unittest.main(argv=sys.argv[:1], verbosity=2)
