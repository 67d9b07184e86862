# Seed Scenario 1 (Sauer 2015, Section 6), with a crow at a table instead of the seed's robot arm.
# Read from the paper (../shared/TOOL-USE.md): the target is a small tool in front, out of reach;
# reaching it needs the long tool; tools are dragged "into the free space" to be grabbed.
# Assumed: sizes and places (metres): T1 the long tool (25 cm) and T2 a short one (10 cm), both
# with their handles at the table's near edge; T3, the target, a 6 cm tool whose hook lies 22 cm
# from the crow's reach region: beyond the beak (6 cm) and T2 (16 cm), within T1 (31 cm). The crow
# may step back along its perch (the region reaches 12 cm behind the table's edge). Things rest on
# the table (top at 0.105 m).
notes: seed scenario 1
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
    pose: {xyz: [0.275, -0.06, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  t3:
    capsule: {radius: 0.004, length: 0.06}
    pose: {xyz: [0.36, 0.02, 0.1095]}
