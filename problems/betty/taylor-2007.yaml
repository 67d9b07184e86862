# After Taylor et al. 2007 (Current Biology 17:1504), the meta-tool task: meat in a box out of reach;
# a long stick in a toolbox, reachable only with a tool; a short stick free (../shared/TOOL-USE.md).
# Assumed (metres): the crow at the table's near edge, its head free to move 12 cm back along the
# perch and from 2.5 to 19.5 cm above the table top (a crow stretching up: room to lift a stick
# over a wall on the way, which the motion between the steps needs); the short stick (10 cm, reach with the beak 16 cm) free on the table; the toolbox a
# channel of walls 3 cm high, open toward the crow, the long stick (25 cm, reach 31 cm) inside it,
# its hook at its near end, 10 cm from the head's region: beyond the beak (6 cm), within the
# short stick; the meat in a box of walls, open toward the crow, 25 cm from the region: beyond
# the short stick, within the long one. Things rest on the table (top at 0.105).
notes: taylor-2007 meta-tool task
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.085], max: [0.70, 0.30, 0.105]}
    - {name: toolbox-left, min: [0.22, -0.150, 0.105], max: [0.55, -0.135, 0.135]}
    - {name: toolbox-right, min: [0.22, -0.085, 0.105], max: [0.55, -0.070, 0.135]}
    - {name: toolbox-back, min: [0.53, -0.150, 0.105], max: [0.55, -0.070, 0.135]}
    - {name: meatbox-left, min: [0.33, 0.035, 0.105], max: [0.47, 0.050, 0.135]}
    - {name: meatbox-right, min: [0.33, 0.110, 0.105], max: [0.47, 0.125, 0.135]}
    - {name: meatbox-back, min: [0.45, 0.035, 0.105], max: [0.47, 0.125, 0.135]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [-0.12, -0.15, 0.13], max: [0.14, 0.15, 0.30]}
bodies:
  short-stick:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.20, 0.1095]}
  long-stick:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.365, -0.11, 0.1095]}
    frames: {hook: [-0.115, 0, 0.004]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.40, 0.08, 0.1155]}
