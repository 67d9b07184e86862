# Seed Scenario 3 (Sauer 2015, Section 6), with a crow instead of the seed's robot arm.
# Read from the paper (../shared/TOOL-USE.md): the target is behind the robot; direct access is
# possible but the seed's motion planner could not produce it; another object is present; the
# seed's plans took "some ten steps" (30+ with single instantiation).
# Assumed: the crow stands on a perch at the table's edge; the target (a 2 cm piece of food) lies on
# a ledge behind it, within beak reach once the crow turns its head; another object (a 3 cm
# stone) lies beside the target; tools T1 and T2 lie on the table in front. A crow turns its head
# freely, so the direct access the seed's arm could not make is one grasp here.
notes: seed scenario 3
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
    - {name: ledge, min: [-0.30, -0.20, 0.085], max: [-0.03, 0.20, 0.105]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [-0.02, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  t1:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.06, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  target:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.06, 0.02, 0.1155]}
  obj:
    box: {size: [0.03, 0.03, 0.03]}
    pose: {xyz: [-0.07, -0.04, 0.1205]}
