# Seed Scenario 4 (Sauer 2015, Section 6), with a crow at a table instead of the seed's robot arm.
# Read from the paper (../shared/TOOL-USE.md): the target is on the right, not directly
# accessible, reachable with one of the longer tools (the seed's plans took up to about 100 steps).
# Assumed: four tools side by side in front, handles at the table's edge: T1 10 cm, T2 15 cm,
# T3 25 cm, T4 30 cm (reach with the beak: 16, 21, 31, 36 cm); the target (2 cm food) lies on the
# right, its hook 25.5 cm from the crow's reach region: only T3 and T4 reach it. Things rest on the
# table.
notes: seed scenario 4
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.55, 0.085], max: [0.70, 0.30, 0.105]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [-0.12, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  t1:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.10, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.15}
    pose: {xyz: [0.225, 0.04, 0.1095]}
  t3:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.02, 0.1095]}
  t4:
    capsule: {radius: 0.004, length: 0.30}
    pose: {xyz: [0.30, -0.08, 0.1095]}
  target:
    sphere: {radius: 0.01}
    pose: {xyz: [0.20, -0.40, 0.1155]}
