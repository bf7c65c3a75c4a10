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
  track_front_m: 1.48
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

transient:
  case: right_480               # speed and pressure of this case
  steering_wheel_angle_deg: -480
  ramp_s: 1.0                   # ramp steer over 1 s
  duration_s: 8
  sample_s: 0.01
