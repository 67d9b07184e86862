# Seed Scenario 2 (Sauer 2015, Section 6) as the seed ran it: a robot arm at a table
# (robots/betty-arm.urdf, on a stand 25 cm behind the table's near edge, its base at the height
# of the top). The bodies and the table are seed-s2's (seed-s2.yaml says what was read from the
# paper and what was assumed). Assumed: the hand's region as in seed-s1-arm.yaml, from 5 cm
# before the table's edge to 10 cm onto it, from the table's top to 30 cm above it.
notes: seed scenario 2, robot arm
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
actor:
  name: base
  kind: arm
  urdf: ../../robots/betty-arm.urdf
  base: {xyz: [-0.25, 0.0, 0.105]}
  # shoulder_pan, shoulder_lift, elbow, forearm_roll, wrist_pitch, wrist_roll (rad): the grasp
  # frame at (0.1, 0, 0.25), its approach axis down, the fingers across y.
  joints: [0, 0.4607, 1.9760, 0, 0.7049, 3.14159]
  region:
    - {min: [-0.05, -0.25, 0.105], max: [0.22, 0.25, 0.30]}
bodies:
  t1:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.08, 0.1095]}
  ball:
    sphere: {radius: 0.02}
    pose: {xyz: [0.39, 0.05, 0.1255]}
