# chain-2: a chain of 2 sticks for domains/betty.
# Written by tools/chain_world (the layout: tools/chain_layout.h; the scenarios:
# docs/tool-use.md). A crow at the near edge of a table, its head anywhere in a strip along the
# edge; stick i, held, reaches stick i+1's hook and not stick i+2's, stick 2 the meat.
# Units: metres and radians; sizes are assumed; gravity is ignored, as in the seed.
notes: chain-2 (tools/chain_world 2 --variant chain)
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.1200, -0.3000, 0.0550], max: [0.4079, 0.3649, 0.1050]}
    - {name: floor, min: [-0.4000, -0.3000, -0.2050], max: [0.1200, 0.3649, -0.1950]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:                          # the head's centre: along the near edge
    - {min: [0.0000, -0.2500, 0.1300], max: [0.1400, 0.2649, 0.1700]}
bodies:
  stick-1:  # along x, its handle within beak reach
    capsule: {radius: 0.004, length: 0.1000}
    pose: {xyz: [0.2390, -0.0600, 0.1100], rpy: [0, 0, 0.0000000]}
    frames: {hook: [0.0500, 0, 0.004]}
  stick-2:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, length: 0.1300}
    pose: {xyz: [0.2958, 0.0650, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.0650, 0, 0.004]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.3279, 0.0, 0.1160]}
