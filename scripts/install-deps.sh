#!/usr/bin/env bash
# Installs graspq's build and test dependencies from Debian 12 packages.
# Non-interactive, idempotent, quick when everything is already present.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git ccache
  libeigen3-dev
  libompl-dev libboost-filesystem-dev
  libfcl-dev
  libnlopt-cxx-dev
  liburdfdom-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libqhull-dev
  libglpk-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  nlohmann-json3-dev
  libcli11-dev
  libyaml-cpp-dev
  libassimp-dev
  libcgal-demo
  assimp-testmodels
  gnuplot-nox
  libtinygltf-dev
  libhdf5-dev python3-h5py
  slurm-wlm munge
  libmujoco-dev
  chromium libpng-dev

  pybind11-dev python3-dev python3-numpy python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# node + npm for the viewer (viewer/package.json): Debian's packages unless a node with npm is already
# installed (e.g. NodeSource's nodejs, which bundles npm and conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  for p in nodejs npm; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
fi

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: missing packages (${missing[*]}); run as root to install them" >&2
    exit 1
  fi
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The browser viewer's JavaScript dependencies (three.js, esbuild), pinned by viewer/package-lock.json.
bash "$(dirname "${BASH_SOURCE[0]}")/install-viewer-deps.sh"
