# The default brake corner of the compact_ehps car (squeal cea; squeal run takes it for the FE
# stage): data/meshes/corner.geo meshed by `make` at three levels -- corner_coarse.inp (tests),
# corner_medium.inp (default), corner_fine.inp (convergence; make build/meshes/corner_fine.inp).
#   squeal cea vehicle_configs/corner_compact_ehps.yaml --out build/corner
#   squeal cea vehicle_configs/corner_compact_ehps.yaml --set mesh.inp=../data/meshes/corner_fine.inp
# squeal run replaces mesh.inp by the corner it meshes from the vehicle config's brake.front
# dimensions (pipeline.corner_mesh: generate; at the compact_ehps values it is this mesh).
mesh:
  inp: ../data/meshes/corner_medium.inp
  units: SI
pads:
  - {name: inner, pad_surface: PAD_IN, disc_surface: DISC_IN, backplate_elset: BACK_IN}     # piston side
  - {name: outer, pad_surface: PAD_OUT, disc_surface: DISC_OUT, backplate_elset: BACK_OUT}  # finger side
sets:
  pressure_surface: PISTON_BOTTOM, BORE_BOTTOM   # the fluid pushes the piston and the caliper apart
  disc_elements: EDISC
# the suspension's connection points on the knuckle, held (squeal run imposes the bridge's
# knuckle-frame displacements here): the two ball joints in translation, the strut clamp in all six
connections:
  - {coupling: lca_outer, dofs: [1, 3]}
  - {coupling: tierod_outer, dofs: [1, 3]}
  - {coupling: strut_knuckle, dofs: [1, 6]}
# the road's load on the wheel, moved to the wheel centre, goes in at the hub (squeal run puts the
# case's Fx, Fy, Fz, Mx, Mz here; My, the brake torque, is reacted through the pads' friction)
wheel_load:
  coupling: hub_bearing
  point_m: [0, 0.725, 0.290]
# how the clamp meets the pads (vehicle_configs/README.md, joints.*): the piston face and the
# caliper fingers press on the backplates and can lift off at an edge, tilt and slip (the deck's
# *TIEs piston_pad and fingers_pad are replaced by contact with Coulomb friction; model: tie
# bonds them again); the pads' ears bear on the bracket's abutments and slip or stick on them
# (model: bushing keeps the deck's ear connectors)
joints:
  piston:  {model: contact, friction_coefficient: 0.3}
  fingers: {model: contact, friction_coefficient: 0.3}
  ears:    {model: contact, friction_coefficient: 0.3}   # each ear on its abutment's end face
# the hub unit (vehicle_configs/README.md, bearing.*): its radial, axial and tilting stiffness from
# Hertz's contact at each ball of the two preloaded rows, in place of the deck's round numbers, at
# the load it carries in the static state (the wheel load and the pads' drag; balls unload on one
# side); the sizes are those of a typical compact car's ball hub unit (no drawing of this car's
# bearing at hand)
bearing:
  model: hertz
  at_operating_load: true
  balls_per_row: 13
  ball_diameter_mm: 11.112
  pitch_diameter_mm: 52
  contact_angle_deg: 35
  row_spacing_mm: 36
  preload_N: 2500
brake:
  pressure_MPa: 1.0
contact:
  penalty_Pa_per_m: 1.0e13
  friction_coefficient: 0.42          # braking: the pads slide (squeal run takes brake.front.pad_friction_coefficient)
  search_m: 0.001
disc:
  axis_point_m: [0, 0.741, 0.290]     # wheel centre line, mid-disc
  axis_direction: [0, 1, 0]           # forward driving: the wheels spin about +y
  speed_kmh: 10
  rolling_radius_m: 0.29
cea:
  mu: [0.2, 0.25, 0.3, 0.35, 0.4, 0.45]
  modes: 200                          # upper bound: the medium mesh has 148 modes below 16 kHz
  f_max_hz: 16000
damping:
  modal_ratio: 0.0
  # Structural loss factors of the deck's materials (the CEA's growth rates are net of them;
  # damping.material=false for none). Representative values, not measured on this brake: grey iron
  # and steel of the order of 1e-3 and friction material 0.05-0.15 (DESIGN.md 5.8; NPTEL IIT Kanpur
  # course 112104040, lecture 9, Table 9.1: steel of order 1e-3, cast iron 1e-2), grey iron the most
  # damped of the irons and nodular iron at 0.22 of it (KTH Stockholm beam tests, relative damping
  # grey : compacted : nodular = 1 : 0.35 : 0.22; SinterCast 2012). Measure your own: generic values
  # misplace squeal (Tirovic, Vianello, Bannister, Proc. IMechE D 233 (2019) 2048-2073).
  loss_factors:
    - {material: GREY_IRON, eta: 0.003}      # disc (ring, hat)
    - {material: NODULAR_IRON, eta: 0.00066} # knuckle, caliper, bracket: 0.22 x grey iron
    - {material: STEEL, eta: 0.001}          # hub, piston, backplates
    - {material: LINING, eta: 0.1}           # friction material
    # the caliper's guide-pin bushes (connectors, no material): rubber, viscous damping ratio ~0.05
    # (Adams and Askenazi, Building Better Products with FEA, 1999; SolidWorks Simulation help,
    # "Viscous damping ratios"), eta = 2 zeta
    - {elset: E_PINS, eta: 0.1}
# each unstable mode's kinetic and strain energy shares per part, and each pad's friction work
# (cea.json modes[].energy; the strongest in case.json and the report)
energy:
  element_sets: RING, HAT, LINING_IN, LINING_OUT, BACK_IN, BACK_OUT, PISTON, CALIPER, BRACKET, HUB, KNUCKLE
