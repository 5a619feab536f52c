#!/usr/bin/env bash
# Makes docs/images/addon_panel.png: Blender's window (under Xvfb) with the Ridges sidebar tab
# beside the ridges of a subdivided cube. Needs the build (scripts/build.sh) and scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
PATH="/usr/bin:$PATH" BLENDER_USER_SCRIPTS="$tmp/scripts" xvfb-run -a -s "-screen 0 1600x1000x24" \
  blender --factory-startup --enable-event-simulate --python tests/blender/ui_tests.py -- \
  --zip "build/ridges-$(sed -n 's/^version = "\(.*\)"/\1/p' blender_manifest.toml).zip" \
  --screenshot "$PWD/docs/images/addon_panel.png"
