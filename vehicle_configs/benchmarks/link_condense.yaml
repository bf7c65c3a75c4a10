# Condensed stiffness of a clamped steel link onto its tip coupling (squeal condense): the 6 x 6
# stiffness the suspension model takes for a flexible part (squeal.condensed/1).
mesh:
  inp: ../../data/meshes/link_c3d20.inp
boundary:
  - {nset: NX0, dofs: [1, 3]}
condense:
  couplings: TIP
  file: link_tip.condensed
