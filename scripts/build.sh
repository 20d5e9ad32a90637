#!/usr/bin/env bash
# Configures and builds graspq into a build directory (reused for incremental rebuilds).
# Usage: scripts/build.sh [--sanitize] [--build-dir DIR] [--target T]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
sanitize=OFF
target=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) sanitize=ON; build_dir="$root/build-asan" ;;
    --build-dir) build_dir="$2"; shift ;;
    --target) target=(--target "$2"); shift ;;
    *) echo "build.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
bash "$root/scripts/install-deps.sh"
# ccache (installed by install-deps.sh) makes rebuilds of a fresh clone or worktree cheap: paths are
# hashed relative to the repository root, so two clones of the same sources share cached objects.
launcher=()
if command -v ccache >/dev/null 2>&1 && [ "${GRASPQ_NO_CCACHE:-0}" != 1 ]; then
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=true
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-8G}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
build_type=Release
bench=ON
# The sanitizer build is for the test suite: no benchmarks (timings under ASan mean nothing).
[ "$sanitize" = ON ] && build_type=RelWithDebInfo && bench=OFF
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" -DGRASPQ_SANITIZE="$sanitize" \
  -DGRASPQ_BUILD_BENCH="$bench" "${launcher[@]}" >/dev/null
jobs="$(nproc)"
cmake --build "$build_dir" -j "$jobs" "${target[@]}"
