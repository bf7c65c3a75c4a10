# The seed-001 test car: a compact car with electro-hydraulic power steering (EHPS), McPherson
# front suspension and a twist-beam rear axle. The seed gives only its K&C values (Table 4) and
# the test matrix; the rest are values a compact car of this class plausibly has, each with its
# source or reasoning. Axes: ISO 8855 (x forward, y left, z up); a steering-wheel angle > 0
# turns left, so the seed's right turns are negative.

vehicle:
  mass_kg: 1300               # kerb ~1220 kg (compact C-segment) + driver and instruments
  sprung_mass_kg: 1140        # m - 4 corners x 40 kg unsprung (wheel, tyre, brake, knuckle, half links)
  cg_height_m: 0.55           # typical C-segment hatchback, 0.52-0.58 m
  sprung_cg_height_m: 0.58    # sprung CG a little above the whole-vehicle CG
  unsprung_cg_height_m: 0.29  # h1 at the wheel centres (= loaded radius)
  roll_centre_height_m: 0.10  # McPherson front ~0.05-0.12 m, twist beam ~0.25 m; at the sprung CG
  yaw_inertia_kgm2: 2000      # m k^2 with k = 1.24 m (~0.48 L)
  roll_inertia_kgm2: 600      # sprung mass about the roll axis: ~350 about its CG + m2 h^2
  roll_yaw_product_kgm2: 0    # symmetric sprung mass assumed
  wheelbase_m: 2.60           # C-segment 2.55-2.70 m
  cg_to_front_axle_m: 1.02    # 61 % front axle load (front-engine, front-wheel drive)
  track_front_m: 1.45         # wheel-centre track of the suspension below (2 x 0.725 m)
  track_rear_m: 1.47

tyres:
  loaded_radius_m: 0.29                      # 195/65 R15 under ~4 kN
  cornering_stiffness_front_N_per_rad: 120000  # 2 x 60 kN/rad at ~4 kN load
  cornering_stiffness_rear_N_per_rad: 110000   # 2 x 55 kN/rad; gives a mild understeer (1.1 deg/g)
  pneumatic_trail_m: 0.03                    # typical at small slip angles

roll:
  stiffness_front_Nm_per_deg: 1221.62   # seed 001 Table 4, K&C test value of the front suspension
  stiffness_rear_Nm_per_deg: 600        # twist-beam rear axle of the class
  damping_Nms_per_rad: 4000             # ~0.3 of critical in roll

steering:
  ratio: 0.06                  # seed 001 Table 4: road-wheel / steering-wheel angle, both wheels
  ackermann_fraction: 0.6      # partial Ackermann, usual for a compact car

brake:
  front:
    piston_diameter_mm: 57          # single-piston floating caliper (DESIGN.md 5.5: 54-57 mm)
    friction_radius_m: 0.108        # mean friction radius of a 280 mm disc
    pad_friction_coefficient: 0.42  # typical NAO/low-met pad
  rear:
    piston_diameter_mm: 34          # small rear caliper
    friction_radius_m: 0.095
    pad_friction_coefficient: 0.40

# Seed 001 road-test matrix: 10 km/h, 1.0 MPa, straight and turned right by 90-480 deg.
cases:
  - {name: straight,  speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: 0}
  - {name: right_090, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -90}
  - {name: right_180, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -180}
  - {name: right_270, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -270}
  - {name: right_360, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -360}
  - {name: right_450, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -450}
  - {name: right_480, speed_kmh: 10, brake_pressure_MPa: 1.0, steering_wheel_angle_deg: -480}
  # The squeal case with the seed's measured front wheel-centre loads (Table 1, means), in ISO
  # wheel axes as the load of the road on the wheel: N and N m. Table 1 as printed changes the
  # sign of Fy, Mx and Mz between the sides (per-side axes with y outboard, z down); both tyres
  # push towards the turn centre, so both Fy are negative here; see vehicle_configs/README.md.
  - name: right_480_measured
    speed_kmh: 10
    brake_pressure_MPa: 1.0
    steering_wheel_angle_deg: -480
    measured_wheel_loads:
      front_left:  [-1010, -850, 4040, 870, 20, -270]
      front_right: [-1020, -640, 3960, 810, 10, 190]

# McPherson front axle (squeal mbd, squeal kc). Left-side hardpoints in the ISO vehicle frame
# (m, origin on the ground below the front axle centre); the right side mirrors y. A compact car's
# geometry: 7.7 deg kingpin inclination, 2.5 deg caster, rear-mounted steering arms and caliper.
suspension:
  hardpoints:
    lca_front_m: [0.020, 0.350, 0.175]       # front LCA bushing on the subframe
    lca_rear_m: [-0.320, 0.380, 0.185]       # rear LCA bushing (the soft, large one)
    lca_outer_m: [0.005, 0.665, 0.130]       # LCA ball joint in the knuckle
    strut_knuckle_m: [-0.010, 0.640, 0.400]  # strut clamp on the knuckle (strut axis lower point)
    strut_spring_m: [-0.018, 0.612, 0.580]   # lower spring seat on the damper tube
    strut_damping_m: [-0.022, 0.596, 0.680]  # rod guide at the top of the tube (piston joint)
    strut_top_m: [-0.030, 0.570, 0.850]      # top mount centre on the body
    tierod_inner_m: [-0.150, 0.330, 0.290]   # inner tie-rod ball on the rack
    tierod_outer_m: [-0.135, 0.630, 0.310]   # steering-arm ball on the knuckle
    wheel_centre_m: [0.000, 0.725, 0.290]
    caliper_mount_upper_m: [-0.080, 0.665, 0.360]  # caliper-bracket bolts on the knuckle
    caliper_mount_lower_m: [-0.080, 0.665, 0.220]
  bushings:
    lca_front: {stiffness_N_per_m: [6.0e6, 6.0e6, 3.0e6], rotational_Nm_per_rad: [50, 300, 300]}
    lca_rear: {stiffness_N_per_m: [1.2e6, 2.5e6, 1.5e6], rotational_Nm_per_rad: [50, 300, 300]}
  top_mount: {stiffness_N_per_m: [1.5e6, 1.5e6, 3.0e6], rotational_Nm_per_rad: [40, 40, 2]}
  spring:
    rate_N_per_mm: 77          # gives the seed's 72-77 N/mm wheel-centre rate (Table 4); see README
    preload_N: 4000            # spring force at the design (loaded) position
  damper: {coefficient_Ns_per_m: 3000}
  strut: {travel_mm: 80}
  steering:
    rack_travel_mm_per_rev: 47  # c-factor: 0.06 road-wheel/steering-wheel angle with this arm
  anti_roll_bar: {rate_N_per_mm: 0}  # the seed's roll stiffness is below k t^2/2: none measurable
  flexible:                     # slender-part sections; nodular iron knuckle arms
    lower_control_arm: {E_GPa: 210, G_GPa: 80, area_mm2: 600, inertia_mm4: 6.0e4, torsion_mm4: 1.0e5}
    tie_rod: {E_GPa: 210, G_GPa: 80, area_mm2: 250, inertia_mm4: 5.0e3, torsion_mm4: 1.0e4}
    strut: {E_GPa: 210, G_GPa: 80, area_mm2: 900, inertia_mm4: 4.0e5, torsion_mm4: 8.0e5}
    knuckle: {E_GPa: 170, G_GPa: 65, area_mm2: 1200, inertia_mm4: 2.0e5, torsion_mm4: 3.0e5}

transient:
  case: right_480               # speed and pressure of this case
  steering_wheel_angle_deg: -480
  ramp_s: 1.0                   # ramp steer over 1 s
  duration_s: 8
  sample_s: 0.01
