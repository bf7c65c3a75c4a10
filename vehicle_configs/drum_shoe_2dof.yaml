# Seed 000 (two-DOF drum-shoe squeal model, leading shoe): first and second torsion modes
# theta1, theta2 about axes at angle alpha, coupled through the friction moment
#   M_f = mu k (lambda d)^2 sin(alpha) sin(theta1 - cos(alpha) theta2).
# All values are the seed's nomenclature table; lever_factor lambda = 2 is the factor that
# reproduces the seed's figures with its own parameters (DESIGN.md 5.1, vehicle_configs/README.md).
model: drum_shoe

shoe:
  inertia_kgm2: [2.00e-4, 3.13e-4]            # I1, I2 (seed: from an FE model of the shoe)
  torsion_stiffness_Nm_per_rad: [2.5e4, 5.5e4] # Kr1, Kr2 (seed: from experiment)
  torsion_damping_Nms_per_rad: [0.24, 0.39]    # Cr1, Cr2
  axis_angle_deg: 45                           # alpha

contact:
  stiffness_N_per_m: 2.0e8          # k, drum-shoe contact stiffness
  normal_force_N: 500               # N
  sliding_velocity_m_per_s: 1.0     # V_B
  pressure_centre_m: 0.010          # d, centre of contact pressure from the shoe CG
  lever_factor: 2                   # lambda (DESIGN.md 5.1)
  friction_coefficient: 0.5         # mu of the transient run (seed Figure 7b)

sweep:
  friction_coefficient: {from: 0.0, to: 0.5, step: 0.01}
  pressure_centre_m: [0.005, 0.010, 0.015]   # seed Figure 7 (a)-(c)

transient:
  duration_s: 0.25
  initial_rad: [0.001, 0.0]
  sample_rate_hz: 40000
