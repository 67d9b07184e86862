# One stick: as two-sticks.yaml, but the meat lies within the short stick's reach (and beyond the
# beak's). A crow at the near edge of a table (its head anywhere in the region box); units are
# metres and radians; things rest on the table (top at 0.105). Sizes are assumed.
notes: one-stick
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.20, 0.085], max: [0.60, 0.20, 0.105]}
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
  short-stick:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.18, 0.06, 0.1095]}
  long-stick:                       # across the table, its handle end at the far left
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.28, -0.02, 0.1095], rpy: [0, 0, 1.5707963]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.25, 0.09, 0.1155]}
