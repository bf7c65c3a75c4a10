# The compact_ehps knuckle (data/meshes/knuckle.geo, meshed by `make` into build/meshes) condensed
# onto its six connection points: the stiffness the McPherson model takes for its flexible knuckle
#   squeal condense vehicle_configs/benchmarks/knuckle_condense.yaml --out build/knuckle
#   squeal mbd vehicle_configs/compact_ehps.yaml \
#       --set suspension.flexible.knuckle.condensed_file=build/knuckle/knuckle.condensed
mesh:
  inp: ../../data/meshes/knuckle.inp
condense:
  couplings: wheel_centre, lca_outer, tierod_outer, strut_knuckle, caliper_mount_upper, caliper_mount_lower
  free_free: true          # no supports: the MBD holds its wheel_centre node
  file: knuckle.condensed
