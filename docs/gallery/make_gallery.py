#!/usr/bin/env python3
"""Renders the gallery (docs/gallery/*.png and docs/gallery/README.md): the paper's figures done
with Ridges, each with the command that made it and its run time.

Usage (after the build):  python3 docs/gallery/make_gallery.py [NAME ...]
Inputs from ../shared/data are skipped when it is missing.
"""
import os
import re
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "..", "shared", "data")
# Every picture is framed on its largest part, stood up by --up auto and keyed.
SIZE = ["--width", "800", "--height", "600", "--legend"]

# name: (title, batch.py arguments, needs shared data)
CASES = {
    "ellipsoid": ("Triaxial ellipsoid (3, 2, 1): its 4 umbilics (lemons) and the three principal "
                  "ellipses", ["--polynomial", "x^2/9+y^2/4+z^2-1", "--box", "-3.3", "3.3",
                               "-3.3", "3.3", "-3.3", "3.3", "--thickness", "0.003"], False),
    "tangle": ("The tangle cube x^4 - 5x^2 + y^4 - 5y^2 + z^4 - 5z^2 + 11.8 = 0 (paper Fig. 6a)",
               ["--polynomial", "x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", "--box", "-3", "3", "-3",
                "3", "-3", "3", "--view", "30", "30"], False),
    "dodecahedron": ("Smooth dodecahedron: every ridge type and its umbilics (paper Fig. 6c)",
                     ["--polynomial", "x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1", "--box",
                      "-1.2", "1.2", "-1.2", "1.2", "-1.2", "1.2", "--view", "30", "30"], False),
    "ct-head": ("CT head at bone level (isovalue 400), defaults: ridges and umbilics under "
                "confidence 0.5 against the scan's measured noise are hidden",
                ["{data}/volumes/cranium_ct_int16_256x256x108.nhdr", "--iso", "400",
                 "--thickness", "0.0012", "--view", "200", "10"], True),
    "ct-head-10mm": ("CT head at bone level, --scale 10 (mm): the scan smoothed to 10 mm "
                     "features, its correlated noise measured at that width; the orbits, the "
                     "nasal aperture, the zygomatic arches and the cranial defect's rim as long "
                     "crests (this scan has no mandible)",
                     ["{data}/volumes/cranium_ct_int16_256x256x108.nhdr", "--iso", "400",
                      "--scale", "10", "--thickness", "0.0012", "--view", "200", "10"], True),
    "walnut": ("Walnut CT (isovalue 4000; the holder behind it), defaults (confidence 0.5)",
               ["{data}/volumes/walnut.nhdr", "--iso", "4000", "--thickness", "0.0012",
                "--view", "215", "20"], True),
    "camel": ("Camel mesh, defaults: the fitted field at the mesh's own feature scale keeps the "
              "legs (paper Fig. 9)", ["{data}/meshes/camel.off"], True),
    "moai": ("Moai mesh, defaults (paper Fig. 9)",
             ["{data}/meshes/moai.off", "--view", "20", "10"], True),
    "screwdriver": ("Screwdriver mesh, defaults (paper Fig. 9)",
                    ["{data}/meshes/screwdriver.off"], True),
    "kitten": ("Kitten point cloud (5,210 points, no faces), defaults: the fitted field at the "
               "cloud's own feature scale keeps the ears", ["{data}/points/kitten.xyz"], True),
}


def main():
    names = sys.argv[1:] or list(CASES)
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(["/usr/bin", env.get("PATH", "")])  # Blender's system Python
    rows = {}
    readme = os.path.join(HERE, "README.md")
    if os.path.isfile(readme):  # keep entries of cases not rendered this time
        with open(readme) as f:
            for block in f.read().split("\n## ")[1:]:
                rows[block.split("\n", 1)[0].strip()] = "## " + block.rstrip() + "\n"
    for name in names:
        title, args, needs_data = CASES[name]
        if needs_data and not os.path.isdir(DATA):
            print(f"{name}: ../shared/data is not here; skipped")
            continue
        args = [a.format(data=os.path.relpath(DATA, ROOT)) for a in args]
        out = os.path.join("docs", "gallery", name + ".png")
        cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
               "addon/batch.py", "--"] + args + ["--out", out] + SIZE
        t = time.perf_counter()
        r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
        seconds = time.perf_counter() - t
        if r.returncode != 0:
            print(f"{name}: failed\n{r.stderr}")
            return 1
        summary = re.search(r"ridges batch: (.*?); wrote", r.stdout).group(1)
        print(f"{name}: {seconds:.1f} s ({summary})")
        os.remove(os.path.join(ROOT, "docs", "gallery", name + ".json"))  # large; not kept
        rows[name] = (f"## {name}\n\n{title}.\n\n![{name}]({name}.png)\n\n"
                      f"```sh\n{' '.join(shlex.quote(c) for c in cmd)}\n```\n\n"
                      f"{summary}; whole command {seconds:.1f} s on a 2-core VM.\n")
    with open(readme, "w") as f:
        f.write("# Gallery\n\nMade by `python3 docs/gallery/make_gallery.py` (after the build) "
                "with `addon/batch.py` in headless Blender 3.4, Workbench engine. Each picture "
                "is framed on the largest connected part of its isosurface (stray bits and the "
                "CT head's headrest are drawn but do not widen the framing), stood up by "
                "`--up auto` and keyed by `--legend`: max ridges are blue, min ridges red, "
                "hyperbolic ridges green (max) and yellow (min), crests thicker, umbilics green "
                "spheres. Each picture's result JSON is written beside it by the command (not "
                "kept here).\n\n")
        for name in CASES:
            if name in rows:
                f.write(rows[name] + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
