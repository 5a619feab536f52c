#!/usr/bin/env bash
# Sets up, builds and runs every test: the release build, the ASan + UBSan build, then a
# bounded, repeatable fuzzing run of every reader (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
(cd build && ctest --output-on-failure --parallel "$(nproc)")
scripts/build.sh sanitize
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-sanitize && ctest --output-on-failure --parallel "$(nproc)")
scripts/fuzz.sh
