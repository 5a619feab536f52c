#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang, ASan + UBSan) for a fixed number of inputs each,
# from a fixed seed, so a run is repeatable: scripts/fuzz.sh [RUNS]   (default 4000 per target;
# CI runs the default, a few minutes in all). A longer hunt: scripts/fuzz.sh 1000000, or run one
# target by hand: build-fuzz/bin/fuzz_mesh_ply -max_total_time=3600 NEW_DIR build-fuzz/seeds/mesh_ply
# Inputs that crash are saved as build-fuzz/crashes/<target>-*; copy each into
# tests/fuzz/regressions/<target>/ once fixed: CTest replays them in every configuration.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-4000}"
scripts/setup.sh >/dev/null
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRIDGES_FUZZ=ON >/dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target ridges_cli \
  $(awk '!/^#/ {print "fuzz_" $1}' tests/fuzz/targets.txt)
# The sanitizer options of this run (not the caller's: scripts/test.sh sets leak checks, which
# OpenVDB's process-lifetime allocations would trip in the seed conversion below).
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=3072
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
rm -rf build-fuzz/seeds build-fuzz/found build-fuzz/crashes
mkdir -p build-fuzz/crashes
# The VDB seed is converted by this build's CLI, in which clang's UBSan flags a cast inside TBB's
# concurrent_hash_map (OpenVDB's accessor registry, not our code): reported, not fatal, there.
UBSAN_OPTIONS=print_stacktrace=0:halt_on_error=0 \
  python3 tests/fuzz/make_seeds.py build-fuzz/seeds build-fuzz/bin/ridges 2>/dev/null
failed=0 passed=0 skipped=0
while read -r name _ _ share; do
  [ -n "$name" ] && [ "${name#\#}" = "$name" ] || continue
  if [ "${share:-100}" = 0 ]; then
    echo "fuzz $name: not in the bounded run (tests/fuzz/targets.txt says why)"
    skipped=$((skipped + 1))
    continue
  fi
  # Slow readers (assimp's OBJ: ~15 inputs/s under ASan) take a share of the runs.
  target_runs=$(( runs * ${share:-100} / 100 ))
  mkdir -p "build-fuzz/found/$name"
  inputs=("build-fuzz/seeds/$name")
  [ -d "tests/fuzz/regressions/$name" ] && inputs+=("tests/fuzz/regressions/$name")
  start=$(date +%s)
  if build-fuzz/bin/fuzz_"$name" -runs="$target_runs" -seed=1 -rss_limit_mb=4096 \
      -malloc_limit_mb=4096 -timeout=20 \
      -max_len=16384 -artifact_prefix="build-fuzz/crashes/$name-" "build-fuzz/found/$name" \
      "${inputs[@]}" > "build-fuzz/$name.log" 2>&1; then
    echo "fuzz $name: $target_runs inputs, no finding ($(( $(date +%s) - start )) s)"
    passed=$((passed + 1))
  else
    echo "fuzz $name: FINDING, see build-fuzz/$name.log and build-fuzz/crashes/"
    tail -n 30 "build-fuzz/$name.log"
    failed=$((failed + 1))
  fi
done < tests/fuzz/targets.txt
rm -f /tmp/ridges-fuzz-*
echo "fuzz: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
