#!/usr/bin/env bash
# Whole-process time of `ridges extract` (start-up, extraction, JSON output) on the paper's
# Fig. 6 surfaces: median of N runs (default 5). Run after the build: bench/extract_paper_surfaces.sh [N]
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "${1:-5}" <<'PY'
import statistics, subprocess, sys, tempfile, time, os
runs = int(sys.argv[1])
cases = {
    "tangle": ["--polynomial", "x^4-5*x^2+y^4-5*y^2+z^4-5*z^2+11.8", "--box", "-3", "3", "-3", "3", "-3", "3"],
    "dodecahedron": ["--polynomial", "x^6+y^6+z^6+20*(x^4*y^2+y^4*z^2+z^4*x^2)-1",
                     "--box", "-1.2", "1.2", "-1.2", "1.2", "-1.2", "1.2"],
}
with tempfile.TemporaryDirectory() as tmp:
    for name, args in cases.items():
        times = []
        for _ in range(runs):
            t0 = time.perf_counter()
            subprocess.run([os.environ.get("RIDGES_CLI") or "build/bin/ridges", "extract", *args, "-o", os.path.join(tmp, "r.json")],
                           check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
        print(f"{name:13s} whole process: median {statistics.median(times):.3f} s "
              f"(min {min(times):.3f}, max {max(times):.3f}) over {runs} runs; target 0.2 s (issue 14)")
PY
