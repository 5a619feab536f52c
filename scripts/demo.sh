#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default input (docs/demo/): the
# differential geometry of the tangle surface of the paper's Fig. 6b at a few points.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
scripts/build.sh release >/dev/null
exec build/bin/ridges probe --polynomial "$(cat docs/demo/tangle.poly)" --box -3 3 -3 3 -3 3 \
  --points docs/demo/tangle_points.txt
