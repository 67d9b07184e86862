# After Wimpenny et al. 2009 (PLoS ONE 4:e6471): four horizontal tubes on the table; the food, a
# medium and a long tool in tubes beyond beak reach; a short tool on the table; the sequence
# short -> medium -> long -> food (../shared/TOOL-USE.md).
# Read from the paper: four horizontal tubes, what lies in three of them, the short tool free, the
# order of use. Assumed (metres): the crow at the table's near edge (top at 0.105), its head free
# along the edge and from 2.5 to 19.5 cm above the table top (room to lift a stick out of its
# channel on the way); each tube is a channel without a roof (4 cm wide, walls 5.5 cm high and
# one voxel, 5 mm, thick) along x, open toward the crow, side by side. Without a roof because a
# stick drawn out of a closed tube in one drag would need the head to travel back the stick's
# length, farther than the perch allows (a crow pulls several times; one `bring` is one pull);
# out of an open channel it is lifted over the wall. The sticks are 4 mm thick, lying in their
# channels with the handle toward the crow and the hook at that end (a tool's tip rakes the
# stick out by its near end); short 10 cm (reach, held, about 0.31 from the table edge), medium
# 18 cm (0.39), long 32 cm (0.53). The medium stick's near end lies 2 cm inside its channel at
# x = 0.25, beyond the beak (which reaches 0.20); the long one's at 0.36, beyond the short stick;
# the meat at 0.49, beyond the medium stick. The fourth channel is empty. A floor 30 cm below the table's near edge catches
# what is let go beyond it.
notes: wimpenny-2009 short -> medium -> long -> food in channels (tubes without roofs)
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.30, 0.055], max: [0.75, 0.32, 0.105]}
    - {name: floor, min: [-0.40, -0.30, -0.205], max: [0.12, 0.32, -0.195]}
    # medium stick's channel: y = -0.05, from x = 0.23
    - {name: medium-channel-left, min: [0.23, -0.075, 0.105], max: [0.50, -0.070, 0.160]}
    - {name: medium-channel-right, min: [0.23, -0.030, 0.105], max: [0.50, -0.025, 0.160]}
    # long stick's channel: y = 0.05, from x = 0.34
    - {name: long-channel-left, min: [0.34, 0.025, 0.105], max: [0.72, 0.030, 0.160]}
    - {name: long-channel-right, min: [0.34, 0.070, 0.105], max: [0.72, 0.075, 0.160]}
    # the food's channel: y = 0.15, from x = 0.44
    - {name: food-channel-left, min: [0.44, 0.125, 0.105], max: [0.62, 0.130, 0.160]}
    - {name: food-channel-right, min: [0.44, 0.170, 0.105], max: [0.62, 0.175, 0.160]}
    # the empty one: y = 0.25, from x = 0.30
    - {name: empty-channel-left, min: [0.30, 0.225, 0.105], max: [0.55, 0.230, 0.160]}
    - {name: empty-channel-right, min: [0.30, 0.270, 0.105], max: [0.55, 0.275, 0.160]}
actor:
  name: base
  kind: crow
  head-radius: 0.02
  beak-length: 0.04
  beak-radius: 0.003
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [0.0, -0.25, 0.13], max: [0.14, 0.27, 0.30]}
bodies:
  short-stick:   # on the table, its handle within beak reach
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.19, -0.15, 0.109]}
  medium-stick:  # in its channel, near end at x = 0.25
    capsule: {radius: 0.004, length: 0.18}
    pose: {xyz: [0.344, -0.05, 0.109]}
    frames: {hook: [-0.09, 0, 0.004]}
  long-stick:    # in its channel, near end at x = 0.36
    capsule: {radius: 0.004, length: 0.32}
    pose: {xyz: [0.524, 0.05, 0.109]}
    frames: {hook: [-0.16, 0, 0.004]}
  meat:          # in the food's channel
    sphere: {radius: 0.01}
    pose: {xyz: [0.50, 0.15, 0.115]}
