# After Weir, Chappell & Kacelnik 2002 (Science 297:981): food in a small bucket at the bottom of
# a vertical tube; a straight piece of garden wire (about 0.8 mm thick, 90 mm long) beside it;
# Betty bent the wire into a hook and lifted the bucket (../shared/TOOL-USE.md).
# Read from the paper: the vertical tube, the bucket at its bottom, a straight 90 mm wire, that a
# hook is needed to lift the bucket and that the crow bent the wire into one. Assumed (metres):
# the tube 10 cm high with a 3 x 3 cm bore (walls one voxel, 5 mm) standing on the table (top at
# 0.105); the bucket a 2 cm cube whose handle (its top) only a hook can take (needs-hook); the
# wire 3 mm thick (the contact tolerance is 1 mm, so a thinner wire would change nothing here)
# lying on the table; bent, its last 15 mm turn up into a hook: the bent form is the 75 mm
# shaft, its tip at the hook's end (the hook's curl is not a collision shape). The crow's head
# may be before the tube, to its left or above its mouth (up to 21.5 cm: room to lift the bucket
# out of the tube on the way, which the motion between the steps needs), never within beak reach
# of the bucket (6 cm); the wire (9 cm) reaches it.
notes: weir-2002 a wire bent into a hook lifts a bucket out of a vertical tube
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.00, -0.20, 0.085], max: [0.40, 0.20, 0.105]}
    - {name: tube-front, min: [0.180, -0.020, 0.105], max: [0.185, 0.020, 0.205]}
    - {name: tube-back, min: [0.215, -0.020, 0.105], max: [0.220, 0.020, 0.205]}
    - {name: tube-left, min: [0.180, -0.020, 0.105], max: [0.220, -0.015, 0.205]}
    - {name: tube-right, min: [0.180, 0.015, 0.105], max: [0.220, 0.020, 0.205]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.08, -0.08, 0.15]}
  region:                          # the head's centre, never within beak reach of the bucket
    - {min: [0.04, -0.15, 0.195], max: [0.30, 0.15, 0.42]}    # above the tube's mouth
    - {min: [0.04, -0.15, 0.13], max: [0.13, 0.15, 0.195]}    # before the tube
    - {min: [0.13, -0.15, 0.13], max: [0.30, -0.07, 0.195]}   # to its left
bodies:
  wire:
    capsule: {radius: 0.0015, length: 0.087}
    pose: {xyz: [0.12, -0.08, 0.1065]}
    bent:
      capsule: {radius: 0.0015, length: 0.072}
      frames: {handle: [-0.0375, 0, 0], tip: [0.03, 0, 0.012]}
  bucket:
    box: {size: [0.02, 0.02, 0.02]}
    pose: {xyz: [0.20, 0.0, 0.1155]}
    frames: {handle: [0, 0, 0.0105], hook: [0, 0, 0.0105]}
    needs-hook: true
