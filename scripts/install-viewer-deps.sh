#!/usr/bin/env bash
# Installs the viewer's npm packages exactly as viewer/package-lock.json pins them (`npm ci`), into
# viewer/node_modules. Quick when they are already installed from the same lockfile (a stamp records it).
# CMake (scene/CMakeLists.txt) bundles them into the viewer page when viewer/node_modules exists.
set -euo pipefail
viewer="$(cd "$(dirname "${BASH_SOURCE[0]}")/../viewer" && pwd)"
stamp="$viewer/node_modules/.graspq-lock.sha256"
want="$(sha256sum "$viewer/package-lock.json" | cut -d' ' -f1)"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  exit 0
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "install-viewer-deps: npm not found (Debian packages nodejs npm); the HTML viewer will be unavailable" >&2
  exit 1
fi
echo "install-viewer-deps: npm ci in $viewer" >&2
(cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
echo "$want" >"$stamp"
