# Real modes of an annular brake disc clamped at its hub (squeal modes). The mesh is the coarse
# C3D8I disc in data/meshes; point mesh.inp at any other .inp (--set mesh.inp=...).
mesh:
  inp: ../../data/meshes/disc_c3d8i_coarse.inp
  units: SI
modes:
  count: 20
  f_max_hz: 20000
boundary:
  - {nset: NINNER, dofs: [1, 3]}      # hub ring clamped in x, y, z
output:
  vtu: true
  vtu_modes: 10
