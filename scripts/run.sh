#!/usr/bin/env bash
# Builds graspq and runs the main job on bundled defaults: `graspq plan` plans grasps for the bundled
# underactuated three-finger gripper on the bundled cylinder (resting on a table) and prints the best
# grasps as a table; the full JSON result (poses, joints, contacts, every measure, approach checks, run
# statistics) goes to build/plan_main.json. Under a minute on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
exec "$root/build/bin/graspq" plan \
  --hand "$root/data/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf" \
  --object "$root/data/objects/cylinder_r30mm_h100mm.obj" \
  --samples 3000 --time 40 --grasps 5 --seed 1 \
  --out "$root/build/plan_main.json" --format table
