# A body given as a mesh (relative to problems/betty, where the world fuzzer reads its inputs).
actor:
  pose: {xyz: [0.05, 0.0, 0.15]}
  region:
    - {min: [0.0, -0.15, 0.13], max: [0.14, 0.15, 0.17]}
environment:
  resolution: 0.005
  boxes:
    - {name: table, min: [0.12, -0.20, 0.085], max: [0.60, 0.20, 0.105]}
bodies:
  l-stick:
    mesh: {file: ../../tests/data/l-stick.obj, scale: 1}
    pose: {xyz: [0.18, 0.02, 0.1095]}
    frames: {handle: [-0.055, 0, 0], tip: [0.056, 0, 0], hook: [0, 0, 0.004]}
  wire:
    capsule: {radius: 0.002, length: 0.08}
    pose: {xyz: [0.3, -0.1, 0.1075], rpy: [0, 0, 0.5]}
    bent:
      capsule: {radius: 0.002, length: 0.06}
      frames: {handle: [-0.03, 0, 0], tip: [0.03, 0, 0.01], hook: [0.03, 0, 0.01]}
  bucket:
    sphere: {radius: 0.01}
    pose: {xyz: [0.25, 0.05, 0.1155]}
    needs-hook: true
