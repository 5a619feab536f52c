#!/usr/bin/env python3
"""Real-data benchmark: runs `ridges extract` on the shared scans and meshes and prints, per input,
the retained cell fraction, seeds, ridges, umbilics, per-stage seconds, wall time and peak memory.

Usage (after the build): python3 bench/real_data.py [NAME ...]   (default: all; needs ../shared/data;
RIDGES_CLI=path picks another build of the tool, e.g. to compare two commits)
"""
import os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "data")
CLI = os.environ.get("RIDGES_CLI") or os.path.join(ROOT, "build", "bin", "ridges")
CASES = {
    "ct-head": ["volumes/cranium_ct_int16_256x256x108.nhdr", "--iso", "400"],
    "walnut": ["volumes/walnut.nhdr", "--iso", "4000"],
    "bunny": ["meshes/bunny.ply"],
    "camel": ["meshes/camel.off"],
    "moai": ["meshes/moai.off"],
    "screwdriver": ["meshes/screwdriver.off"],
    "fandisk": ["meshes/fandisk.off"],
    "kitten": ["points/kitten.xyz"],
}


SUMMARY = """
import json, sys
d = json.load(open(sys.argv[1]))
s = d["stats"]; st = s["stages"]
print(f"{100 * s['cells']['retained_fraction']:7.2f}% {sum(s['seeds'].values()):8d} "
      f"{len(d['ridges']):7d} {len(d['umbilics']):8d} {st['cells']:6.1f} {st['seeds']:7.1f} "
      f"{st['umbilics']:6.1f} {st['tracing']:7.1f}")
"""


def main():
    if not os.path.isdir(DATA):
        print("real_data: ../shared/data is not here; nothing to measure")
        return 0
    names = sys.argv[1:] or list(CASES)
    print(f"{'input':12s} {'retained':>8s} {'seeds':>8s} {'ridges':>7s} {'umbilics':>8s} "
          f"{'cells':>6s} {'seeds s':>7s} {'umb s':>6s} {'trace s':>7s} {'wall s':>7s} {'peak MB':>8s}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            args = CASES[name]
            out = os.path.join(tmp, name + ".json")
            t0 = time.perf_counter()
            child = subprocess.Popen([CLI, "extract", os.path.join(DATA, args[0]), *args[1:],
                                      "-o", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            stderr = child.stderr.read().decode()
            _, status, usage = os.wait4(child.pid, 0)  # this child's own peak memory
            wall = time.perf_counter() - t0
            peak = usage.ru_maxrss
            if os.waitstatus_to_exitcode(status) != 0:
                print(f"{name:12s} failed: {stderr.strip()}")
                continue
            # Summarised in a child process: a large result loaded here would inflate the peak
            # memory that later children inherit at fork.
            summary = subprocess.run([sys.executable, "-c", SUMMARY, out], capture_output=True,
                                     text=True, check=True).stdout.rstrip()
            print(f"{name:12s} {summary} {wall:7.1f} {peak / 1024:8.0f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
