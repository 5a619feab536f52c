"""Blender's primitives, exported to OBJ by Blender itself, through `ridges extract` at its
defaults: spheres have no ridges and say so; the default cube has its 12 edge crests.
    python3 test_primitives.py BLENDER RIDGES_CLI"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    blender, cli = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                        os.path.join(HERE, "export_primitives.py"), "--", tmp],
                       check=True, capture_output=True, timeout=300)
        failures = []
        for name in ("uv_sphere", "ico_sphere", "cube"):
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
            else:
                long_crests = [r for r in ridges if r["curvature"] == "max" and r["length"] > 1.5
                               and r["class"].count("crest") > 0.8 * len(r["class"])]
                if len(long_crests) != 12:
                    failures.append(f"cube: {len(long_crests)} edge crests, not 12")
            print(f"{name}: {len(ridges)} ridges, {len(result['umbilics'])} umbilics")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    print("primitives: ok")


main()
