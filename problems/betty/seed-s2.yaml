# Seed Scenario 2 (Sauer 2015, Section 6), with a crow at a table instead of the seed's robot arm.
# Read from the paper (../shared/TOOL-USE.md): the target is a green ball, reachable via the long
# tool in front; for the seed's arm it was "in principle reachable with the first step", but its
# motion planner could not turn enough.
# Assumed: the ball (4 cm across) lies 25 cm from the crow's reach region, out of beak reach; T1
# (25 cm, reach 31 cm) lies in front with its handle at the table's edge. Things rest on the table.
notes: seed scenario 2
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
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
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.08, 0.1095]}
  ball:
    sphere: {radius: 0.02}
    pose: {xyz: [0.39, 0.05, 0.1255]}
