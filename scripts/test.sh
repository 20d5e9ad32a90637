#!/usr/bin/env bash
# Builds graspq and runs the whole test suite with CTest (prints CTest's summary line).
# Usage: scripts/test.sh            release build in build/
#        scripts/test.sh --sanitize AddressSanitizer + UBSan build in build-asan/ (fails on any report)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
args=()
if [ "${1:-}" = "--sanitize" ]; then
  build_dir="$root/build-asan"
  args=(--sanitize)
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi
bash "$root/scripts/build.sh" "${args[@]}"
cd "$build_dir"
ctest --output-on-failure -j "$(nproc)" --timeout 1200
