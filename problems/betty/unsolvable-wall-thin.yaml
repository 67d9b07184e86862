# unsolvable-wall-thin: a chain of 3 sticks for domains/betty.
# Written by tools/chain_world (the layout: tools/chain_layout.h; the scenarios:
# docs/tool-use.md). A crow at the near edge of a table, its head anywhere in a strip along the
# edge; stick i, held, reaches stick i+1's hook and not stick i+2's, stick 3 the meat.
# Units: metres and radians; sizes are assumed; gravity is ignored, as in the seed.
# Unsolvable: stick 2 lies in a closed cage, walls and lid 5 mm thick, so the chain breaks there.
notes: unsolvable-wall-thin (tools/chain_world 3 --variant wall --blocked 2 --cage-wall 0.005)
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.1200, -0.3950, 0.0550], max: [0.4379, 0.4071, 0.1050]}
    - {name: floor, min: [-0.4000, -0.3950, -0.2050], max: [0.1200, 0.4071, -0.1950]}
    - {name: cage-wall-near, min: [0.2808, -0.3450, 0.1050], max: [0.2858, -0.1850, 0.1250]}
    - {name: cage-wall-far, min: [0.3058, -0.3450, 0.1050], max: [0.3108, -0.1850, 0.1250]}
    - {name: cage-wall-left, min: [0.2808, -0.3450, 0.1050], max: [0.3108, -0.3400, 0.1250]}
    - {name: cage-wall-right, min: [0.2808, -0.1900, 0.1050], max: [0.3108, -0.1850, 0.1250]}
    - {name: cage-lid, min: [0.2808, -0.3450, 0.1200], max: [0.3108, -0.1850, 0.1250]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:                          # the head's centre: along the near edge
    - {min: [0.0000, -0.2500, 0.1300], max: [0.1400, 0.3071, 0.1700]}
bodies:
  stick-1:  # along x, its handle within beak reach
    capsule: {radius: 0.004, length: 0.1000}
    pose: {xyz: [0.2390, -0.0600, 0.1100], rpy: [0, 0, 0.0000000]}
    frames: {hook: [0.0500, 0, 0.004]}
  stick-2:  # as far out as its rung, but shut in a cage
    capsule: {radius: 0.004, length: 0.1300}
    pose: {xyz: [0.2958, -0.2650, 0.1100], rpy: [0, 0, 1.5707963]}
    frames: {hook: [0.0650, 0, 0.004]}
  stick-3:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, length: 0.1600}
    pose: {xyz: [0.3258, 0.0800, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.0800, 0, 0.004]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.3579, 0.0, 0.1160]}
