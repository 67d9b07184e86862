# problems/betty/seed-s3-pane.yaml without the long stick t1: small enough for A* in a test
# (tests/cli_test.cc, learned rejections against exact ones).
notes: seed scenario 3, the pane
motion: require
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [-0.30, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
    - {name: pane,   min: [0.015, -0.30, 0.14], max: [0.02, 0.30, 0.20]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.06, 0.0, 0.15]}
  region:
    - {min: [-0.05, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  target:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.085, 0.02, 0.1155]}
  obj:
    box: {size: [0.03, 0.03, 0.03]}
    pose: {xyz: [-0.12, -0.06, 0.1205]}
