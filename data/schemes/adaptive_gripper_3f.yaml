# Actuation schemes of the adaptive three-finger gripper (data/hands/adaptive_gripper_3f). Format:
# docs/formats/schemes.md.
format: graspq-schemes/1
hand: adaptive_gripper_3f
schemes:
  # Its own actuators: one adaptive tendon per finger (ratios 1 : 0.8 : 0.6) and a scissor input.
  - name: own
    kind: actuators
  # One actuator per joint (10 inputs).
  - name: full
    kind: fully_actuated
  # A single input closing all three fingers (one motor through a differential), scissor fixed.
  - name: single_motor
    kind: custom
    inputs:
      - name: close_all
        ratios: {finger_a_j1: 1, finger_a_j2: 0.8, finger_a_j3: 0.6, finger_b_j1: 1, finger_b_j2: 0.8, finger_b_j3: 0.6,
                 finger_c_j1: 1, finger_c_j2: 0.8, finger_c_j3: 0.6}
        closing_sign: 1
        adaptive: true
