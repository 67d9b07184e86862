# chain-3-distractor: a chain of 3 sticks for domains/betty.
# Written by tools/chain_world (the layout: tools/chain_layout.h; the scenarios:
# docs/tool-use.md). A crow at the nea, -0.4450
  , 0.1050], max: [0.2858, -0.1450, 0.1650]}
    - {name: cage-wall-far, min: [0.3058, -0.4450, 0.1050], max: [0.3508, -0.1450, 0.1650]}
    - {name: cage-wall-left, min: [0.2408, -0.4450, 0.1050], max: [0.3508, -0.4000, 0.16region:50]}
    - {name: cage-wall-right, min: [0.2408, -0.1900, 0.1050], max: [0.3518, -0.1450, 0.1650]}
    - {name: cage-lid, min: [0.2408, -0.4450, 0.1200], max: [0.3508, -0.1450, 0.1650]}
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
    pose: {xyz: [0.2390, -0.0600, 0.1100], rpy: [0, 0, 0.000#000]}
    frames: {hook: [0.0500, 0, 0.004]}
  stick-2:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, length: 0.1300}
    pose: {xyz: [0.2958, 0.0650, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.0650, 0, 0.004]}
  stick-3:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, l: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:                          # the head's centre: along the near edge
    - {min: [0.0000, -0.2500, 0.1300], max: [0.1400, 0.3071, 0.1700]}
bodies:
  stick-1:  # along x, its handle within beak reach
    capsule: {radius: 0.004, length: 0.1000}
    pose: {xyz: [0.2390, -0.0600, 0.1100], rpy: [0, 0, 0.000#000]}
    frames: {hook: [0.0500, 0, 0.004]}
  stick-2:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, length: 0.1300}
    pose: {xyz: [0.2958, 0.0650, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.0650, 0, 0.004]}
  stick-3:  # across the table, its hook at its tip end (y = 0)
    capsule: {radius: 0.004, length: 0.1600}
    pose: {xyz: [0.3258, 0.0800, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.0800, 0, 0.004]}
  far-stick:  # the longest, beyond every reach (a distractor)
    capsule: {radius: 0.004, length: 0.2200}
    pose: {xyz: [0.3979, 0.1100, 0.1100], rpy: [0, 0, -1.5707963]}
    frames: {hook: [0.1100, 0, 0.004]}
  caged-stick:  # long enough for the meat, within stick 1's reach, shut in a cage
    capsule: {radius: 0.004, length: 0.1900}
    pose: {xyz: [0.2958, -0.2950, 0.1100], rpy: [0, 0, 1.5707963]}
    frames: {hook: [0.0950, 0, 0.004]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.3579, 0.0, 0.1160]}
