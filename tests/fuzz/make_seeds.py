#!/usr/bin/env python3
"""Writes a small seed corpus for each fuzz target: SEEDS/<target>/<files>.

Usage: make_seeds.py SEEDS [RIDGES_CLI]   (the CLI converts a tiny NRRD into the VDB seed)
Seeds are small on purpose: each fuzz run reads many thousands of inputs."""
import math
import os
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
from test_cli import OCTAHEDRON_F, OCTAHEDRON_V, octahedron, tiny_nifti  # noqa: E402


def put(root, target, name, data):
    folder = os.path.join(root, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return os.path.join(folder, name)


def tiny_volume(n=6):
    return [math.exp(-((i - 2.5) ** 2 + (j - 2.5) ** 2 + (k - 2.5) ** 2) / 4)
            for k in range(n) for j in range(n) for i in range(n)]


def main():
    root = sys.argv[1]
    cli = sys.argv[2] if len(sys.argv) > 2 else None
    for i, text in enumerate(["x^2+y^2+z^2-1", "x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8",
                              "(x-1)*(y+2)/3-z^3", "-(-x)^2+1.5e-3*y*z"]):
        put(root, "polynomial", f"p{i}.txt", text)
    put(root, "mesh_ply", "ascii.ply", octahedron("ply"))
    put(root, "mesh_ply", "binary.ply", octahedron("bply"))
    put(root, "mesh_off", "octahedron.off", octahedron("off"))
    obj = "".join("v %g %g %g\n" % p for p in OCTAHEDRON_V)
    obj += "".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in OCTAHEDRON_F)
    put(root, "mesh_obj", "octahedron.obj", obj)
    stl = "solid o\n" + "".join(
        "facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % OCTAHEDRON_V[v]
                                                     for v in t) + "endloop\nendfacet\n"
        for t in OCTAHEDRON_F) + "endsolid o\n"
    put(root, "mesh_stl", "octahedron.stl", stl)
    put(root, "points", "p.xyz", "".join("%g %g %g 0 0 1\n" % p for p in OCTAHEDRON_V))
    values = tiny_volume()
    body = b"".join(struct.pack("<f", v) for v in values)
    nrrd = put(root, "nrrd", "tiny.nrrd", b"NRRD0004\ntype: float\ndimension: 3\nsizes: 6 6 6\n"
               b"spacings: 1 1 2\nendian: little\nencoding: raw\n\n" + body)
    put(root, "nifti", "tiny.nii", tiny_nifti())
    rbs = "ridges-bspline 1\ndegree 3 3 3\n" + "".join(
        f"knots {a} 0 0 0 0 1 1 1 1\n" for a in "xyz") + "coefficients 4 4 4\n" + " ".join(
        str(i / 3) for _ in range(16) for i in range(4)) + "\n"
    put(root, "rbs", "cube.rbs", rbs)
    if cli:
        os.makedirs(os.path.join(root, "vdb"), exist_ok=True)
        subprocess.run([cli, "convert", nrrd, os.path.join(root, "vdb", "tiny.vdb")],
                       check=True, capture_output=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
