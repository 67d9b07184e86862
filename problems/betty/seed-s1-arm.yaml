# Seed Scenario 1 (Sauer 2015, Section 6) as the seed ran it: a robot arm at a table
# (robots/betty-arm.urdf, on a stand 25 cm behind the table's near edge, its base at the height
# of the top). The bodies are seed-s1's: T1 the
# long tool (25 cm), T2 a short one (10 cm), T3 the target, a 6 cm tool out of the hand's reach.
# Assumed: the hand's region, where the arm's grasp frame may go: from 5 cm before the table's
# edge to 10 cm onto it (the grasp point reaches T1's and T2's handles, not T3; it reaches as far
# as seed-s1's crow's beak), from the table's top to 30 cm above it. (The arm folds its hand no
# closer than about 15 cm to its base.) The arm starts with its hand over the edge, pointing down.
notes: seed scenario 1, robot arm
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
    pose: {xyz: [0.275, -0.06, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  t3:
    capsule: {radius: 0.004, length: 0.06}
    pose: {xyz: [0.36, 0.02, 0.1095]}
