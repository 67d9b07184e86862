# An environment from an OctoMap file (.bt; relative to problems/betty).
tolerances: {contact: 0.001, position-quantum: 0.0001, angle-quantum: 0.0001}
outcomes: 3
motion: plan
environment:
  octomap: ../../tests/fuzz/assets/shelf.bt
actor:
  name: crow
  kind: crow
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
bodies:
  stick:
    box: {size: [0.1, 0.008, 0.008]}
    pose: {xyz: [0.2, 0.0, 0.1045]}
  rod:
    cylinder: {radius: 0.004, length: 0.1}
    pose: {xyz: [0.2, 0.05, 0.1045]}
