# Seed Scenario 3 as the seed's robot met it (Sauer 2015, Section 6; ../shared/TOOL-USE.md): the
# target is behind the actor, "direct access possible" but the motion planner could not produce
# it; another object lies beside it; the seed's plans took some ten steps, or failed after an hour.
# Here a transparent pane (an assumed 5 mm sheet) stands between the crow and the ledge behind it,
# from 3.5 cm above the table up past the top of the head's region. The head's region reaches
# past the pane, so a grasp of the target is a pose the beak can take (grabbable holds: the direct
# access), but no motion gets the head there. A stick fits through the slot under the pane.
#   motion: require (this file's default, below) finds that the pane parts the region
#   (geometry/motion.h, separated) and plans with the short stick: grab it, hook the target
#   through the slot, drag it out, let both go, take the target;
#   --plugin-option geometry:motion=plan plans the one-step grasp and warns that it has no motion.
# Sizes and places are assumed; the crow and tools are as in seed-s3.yaml.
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
  t1:
    capsule: {radius: 0.004, length: 0.25}
    pose: {xyz: [0.275, -0.06, 0.1095]}
  t2:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.20, 0.09, 0.1095]}
  target:
    sphere: {radius: 0.01}
    pose: {xyz: [-0.085, 0.02, 0.1155]}
  obj:
    box: {size: [0.03, 0.03, 0.03]}
    pose: {xyz: [-0.12, -0.06, 0.1205]}
