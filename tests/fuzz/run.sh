#!/usr/bin/env bash
# Builds the libFuzzer harnesses and runs each one (tests/fuzz/README.md).
#
#   tests/fuzz/run.sh [SECONDS] [BUILD_DIR] [HARNESS...]
#
# SECONDS per harness (default 60), BUILD_DIR (default build-fuzzers), the
# harnesses (default all: network_json gltf glb). Each first replays its seeds
# (tests/fuzz/corpus/NAME) and kept regression inputs (tests/fuzz/regressions/NAME),
# then mutates them for SECONDS, with the RSS limit of CI (2048 MB) and a
# per-input timeout. New inputs go to BUILD_DIR/corpus/NAME, a crash to
# BUILD_DIR/crashes/NAME/; the exit status is non-zero on any crash, leak,
# sanitizer report, broken invariant, timeout or out-of-memory.
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds="${1:-60}"
build="${2:-build-fuzzers}"
shift $(( $# > 2 ? 2 : $# ))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(network_json gltf glb)

cxx="${CXX_FOR_FUZZING:-$(command -v clang++-14 || command -v clang++)}"
mkdir -p "$build"
if ! { cmake -S tests/fuzz -B "$build" -DCMAKE_CXX_COMPILER="$cxx" && cmake --build "$build" -j"$(nproc)"; } >"$build/build.log" 2>&1; then
  cat "$build/build.log" >&2
  echo "tests/fuzz/run.sh: the fuzz build failed" >&2
  exit 1
fi

for h in "${harnesses[@]}"; do
  dict=tests/fuzz/gltf.dict
  [ "$h" = network_json ] && dict=tests/fuzz/network_json.dict
  mkdir -p "$build/corpus/$h" "$build/crashes/$h"
  echo "+ fuzz $h for ${seconds}s"
  "$build/gregfold_fuzz_$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=25 -max_len=16384 \
    -dict="$dict" -artifact_prefix="$build/crashes/$h/" -print_final_stats=1 \
    "$build/corpus/$h" "tests/fuzz/corpus/$h" "tests/fuzz/regressions/$h"
done
