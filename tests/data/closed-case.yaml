# A stick shut in a closed case on the table (four walls and a lid, named boxes): the 3-D viewer
# must let it show through (tests/viewer_browser_test.cc). The crow takes the meat, lying before
# it within the beak's reach: a plan of one step. Otherwise as problems/betty/one-stick.yaml.
notes: closed-case
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.20, 0.085], max: [0.60, 0.20, 0.105]}
    - {name: case-front, min: [0.29, -0.07, 0.105], max: [0.49, -0.06, 0.135]}
    - {name: case-back, min: [0.29, 0.00, 0.105], max: [0.49, 0.01, 0.135]}
    - {name: case-left, min: [0.29, -0.06, 0.105], max: [0.30, 0.00, 0.135]}
    - {name: case-right, min: [0.48, -0.06, 0.105], max: [0.49, 0.00, 0.135]}
    - {name: case-lid, min: [0.29, -0.07, 0.135], max: [0.49, 0.01, 0.145]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  stick:                            # in the case, 1.6 cm from its walls, 2 cm under its lid
    capsule: {radius: 0.004, length: 0.14}
    pose: {xyz: [0.39, -0.03, 0.1095]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.17, 0.05, 0.1155]}
