#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default input (docs/demo/): the ridges of
# the tangle surface of the paper's Fig. 6b, written to build/demo/ as JSON, VTK and OBJ.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
scripts/build.sh release >/dev/null
mkdir -p build/demo
build/bin/ridges extract --polynomial "$(cat docs/demo/tangle.poly)" --box -3 3 -3 3 -3 3 \
  -o build/demo/tangle.json --vtk build/demo/tangle.vtk --obj build/demo/tangle.obj
echo "demo: wrote build/demo/tangle.json, tangle.vtk (open in ParaView), tangle.obj"
