#!/usr/bin/env bash
# Builds graspq and runs the main job on bundled defaults.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
exec "$root/build/bin/graspq" score --format table "$root/data/grasps/fig1_three_contacts.json"
