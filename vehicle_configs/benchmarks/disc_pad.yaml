# Generic disc-pad CEA (squeal cea): an annular grey-iron disc clamped at its hub and one pad
# (lining + steel backplate) pressed on its top face. mesh.inp may point at any .inp with the same
# surface names (--set mesh.inp=...); the mesh here is written by `build/meshgen disc_pad`.
mesh:
  inp: ../../data/meshes/disc_pad_coarse.inp
  units: SI
boundary:
  - {nset: NHUB, dofs: [1, 3]}        # disc clamped at the hub radius
  - {nset: NPADTOP, dofs: [1, 2]}     # the pad's abutments hold it in the disc plane
sets:
  disc_contact_surface: SDISC
  pad_contact_surface: SPAD
  pressure_surface: SPADTOP
brake:
  pressure_MPa: 1.0
contact:
  penalty_Pa_per_m: 1.0e13            # normal stiffness per area (a stiff lining contact)
  search_m: 0.001
disc:
  axis_point_m: [0, 0, 0]
  axis_direction: [0, 0, 1]           # rotation about +z: the disc slides along +theta under the pad
cea:
  mu: [0.2, 0.3, 0.4, 0.5, 0.6]
  modes: 60
  f_max_hz: 16000
damping:
  modal_ratio: 0.0
