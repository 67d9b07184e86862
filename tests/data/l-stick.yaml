# An L-shaped hook stick given as a mesh (l-stick.obj, a closed mesh of 20 triangles): the
# storyboard draws the mesh's own outline in each view, not its convex hull (tests/render_test.cc).
# As problems/betty/one-stick.yaml with the short stick an L and no long stick; the crow takes it.
notes: l-stick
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
  l-stick:
    mesh: {file: l-stick.obj}
    pose: {xyz: [0.18, 0.02, 0.1095]}
    frames: {handle: [-0.055, 0, 0], tip: [0.056, 0, 0], hook: [0, 0, 0.004]}
  meat:
    sphere: {radius: 0.01}
    pose: {xyz: [0.25, 0.05, 0.1155]}
