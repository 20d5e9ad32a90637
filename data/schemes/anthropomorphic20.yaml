# Actuation schemes of the 20-DOF anthropomorphic hand (data/hands/anthropomorphic20), for
#   graspq compare-actuation --hand data/hands/anthropomorphic20/anthropomorphic20.urdf \
#     --schemes data/schemes/anthropomorphic20.yaml --objects ... --out DIR
# Format: docs/formats/schemes.md. Ratios are transmission ratios (q_dot = ratios * u_dot), joint names as in
# the hand's joint_order.
format: graspq-schemes/1
hand: anthropomorphic20
schemes:
  # The first 1..6 PCA postural synergies (expands to syn1 ... syn6).
  - name: syn
    kind: synergies
    basis: pca
    synergies: [1, 2, 3, 4, 5, 6]
  # One actuator per joint (20 inputs).
  - name: full
    kind: fully_actuated
  # One tendon per finger flexing its three flexion joints with ratios 1 : 0.8 : 0.6 (adaptive), plus one
  # thumb opposition input (thumb_j1) — a tendon-driven underactuated hand (6 inputs).
  - name: tendons
    kind: custom
    inputs:
      - {name: thumb_opposition, ratios: {thumb_j1: -1}}
      - {name: thumb, ratios: {thumb_j2: 1, thumb_j3: 0.8, thumb_j4: 0.6}}
      - {name: index, ratios: {index_j2: 1, index_j3: 0.8, index_j4: 0.6}}
      - {name: middle, ratios: {middle_j2: 1, middle_j3: 0.8, middle_j4: 0.6}}
      - {name: ring, ratios: {ring_j2: 1, ring_j3: 0.8, ring_j4: 0.6}}
      - {name: little, ratios: {little_j2: 1, little_j3: 0.8, little_j4: 0.6}}
