# Seed Scenario 3 (Sauer 2015, Section 6) as the seed ran it: a robot arm at a table
# (robots/betty-arm.urdf, on a stand 25 cm behind the table's near edge, its base at the height
# of the top). Read from the paper (../shared/TOOL-USE.md): the target is behind the robot;
# direct access is possible but the seed's motion planner could not produce it; another object is
# present. Assumed: the target (a 2 cm piece) and a 3 cm stone lie on a ledge behind the arm and
# to its left, 125 degrees round from the table; the hand may be over the table's edge (as in
# seed-s1-arm.yaml), over the ledge, or anywhere to the arm's left between them, up to 35 cm
# high; tools T1 and T2 lie on the table in front (seed-s3's).
# Reaching the target means turning the shoulder round: a motion of the joints, not of the hand
# along a line (which would pass through the arm's own base).
notes: seed scenario 3, robot arm
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
    - {name: ledge, min: [-0.60, 0.12, 0.085], max: [-0.30, 0.42, 0.105]}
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
    - {min: [-0.55, 0.15, 0.105], max: [-0.35, 0.40, 0.30]}
    - {min: [-0.45, 0.0, 0.105], max: [0.1, 0.45, 0.35]}    # to the arm's left, between them
bodies:
  t1:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.06, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  target:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.45, 0.28, 0.1155]}
  obj:
    box: {size: [0.03, 0.03, 0.03]}
    pose: {xyz: [-0.40, 0.20, 0.1205]}
