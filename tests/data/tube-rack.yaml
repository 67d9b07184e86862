# A rack of six tubes, each of four named boxes (its left and right walls, its roof and its far
# end), as tool-use worlds made by generators have them: the storyboard's labels must neither
# cover one another nor pile up unreadably (tests/render_test.cc). From the side the four boxes
# of every tube lie over one another. The crow takes the stick on the table (a plan of one step);
# sticks lie in five of the tubes.
notes: tube-rack
tolerances: {contact: 0.001}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.24, 0.085], max: [0.60, 0.24, 0.105]}
    - {name: tube-1-left, min: [0.300, -0.171, 0.105], max: [0.456, -0.165, 0.146]}
    - {name: tube-1-right, min: [0.300, -0.135, 0.105], max: [0.456, -0.129, 0.146]}
    - {name: tube-1-top, min: [0.300, -0.171, 0.140], max: [0.456, -0.129, 0.146]}
    - {name: tube-1-end, min: [0.450, -0.165, 0.105], max: [0.456, -0.135, 0.140]}
    - {name: tube-2-left, min: [0.300, -0.111, 0.105], max: [0.456, -0.105, 0.146]}
    - {name: tube-2-right, min: [0.300, -0.075, 0.105], max: [0.456, -0.069, 0.146]}
    - {name: tube-2-top, min: [0.300, -0.111, 0.140], max: [0.456, -0.069, 0.146]}
    - {name: tube-2-end, min: [0.450, -0.105, 0.105], max: [0.456, -0.075, 0.140]}
    - {name: tube-3-left, min: [0.300, -0.051, 0.105], max: [0.456, -0.045, 0.146]}
    - {name: tube-3-right, min: [0.300, -0.015, 0.105], max: [0.456, -0.009, 0.146]}
    - {name: tube-3-top, min: [0.300, -0.051, 0.140], max: [0.456, -0.009, 0.146]}
    - {name: tube-3-end, min: [0.450, -0.045, 0.105], max: [0.456, -0.015, 0.140]}
    - {name: tube-4-left, min: [0.300, 0.009, 0.105], max: [0.456, 0.015, 0.146]}
    - {name: tube-4-right, min: [0.300, 0.045, 0.105], max: [0.456, 0.051, 0.146]}
    - {name: tube-4-top, min: [0.300, 0.009, 0.140], max: [0.456, 0.051, 0.146]}
    - {name: tube-4-end, min: [0.450, 0.015, 0.105], max: [0.456, 0.045, 0.140]}
    - {name: tube-5-left, min: [0.300, 0.069, 0.105], max: [0.456, 0.075, 0.146]}
    - {name: tube-5-right, min: [0.300, 0.105, 0.105], max: [0.456, 0.111, 0.146]}
    - {name: tube-5-top, min: [0.300, 0.069, 0.140], max: [0.456, 0.111, 0.146]}
    - {name: tube-5-end, min: [0.450, 0.075, 0.105], max: [0.456, 0.105, 0.140]}
    - {name: tube-6-left, min: [0.300, 0.129, 0.105], max: [0.456, 0.135, 0.146]}
    - {name: tube-6-right, min: [0.300, 0.165, 0.105], max: [0.456, 0.171, 0.146]}
    - {name: tube-6-top, min: [0.300, 0.129, 0.140], max: [0.456, 0.171, 0.146]}
    - {name: tube-6-end, min: [0.450, 0.135, 0.105], max: [0.456, 0.165, 0.140]}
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
  stick-1:
    capsule: {radius: 0.004, length: 0.10}
    pose: {xyz: [0.18, 0.06, 0.1095]}
  stick-2:
    capsule: {radius: 0.004, length: 0.12}
    pose: {xyz: [0.38, -0.090, 0.1095]}
  stick-3:
    capsule: {radius: 0.004, length: 0.12}
    pose: {xyz: [0.38, -0.030, 0.1095]}
  stick-4:
    capsule: {radius: 0.004, length: 0.12}
    pose: {xyz: [0.38, 0.030, 0.1095]}
  stick-5:
    capsule: {radius: 0.004, length: 0.12}
    pose: {xyz: [0.38, 0.090, 0.1095]}
  stick-6:
    capsule: {radius: 0.004, length: 0.12}
    pose: {xyz: [0.38, 0.150, 0.1095]}
