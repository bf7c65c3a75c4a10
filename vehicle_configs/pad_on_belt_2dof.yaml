# Two-DOF pad-on-belt mode-coupling model (Hoffmann-type minimal model, DESIGN.md 5.1): a pad mass
# on two inclined springs, pressed on a belt moving in +x through a normal contact spring.
# With K11 = sum k_i cos^2 a_i, k12 = sum k_i cos a_i sin a_i, K22 = sum k_i sin^2 a_i + k3 and
# no damping, flutter starts at
#   mu_crit = (-k12 - (K11 - K22)^2 / (4 k12)) / k3     (k12 < 0)
# These illustrative values give K11 = 2.25e6, k12 = -4.33e5, K22 = 2.75e6 N/m and
# mu_crit = 0.2887 undamped; modes near 240 Hz.
model: pad_on_belt

mass_kg: 1.0
springs:
  stiffness_N_per_m: [1.0e6, 2.0e6]   # k1, k2
  angle_deg: [30, 150]                # a1, a2 from the belt direction towards the normal
damping_Ns_per_m: 2.0                 # c, in x and y

contact:
  stiffness_N_per_m: 2.0e6            # k3
  normal_force_N: 100                 # N0
  belt_velocity_m_per_s: 1.0          # v
  friction_coefficient: 0.35          # mu of the transient run

sweep:
  friction_coefficient: {from: 0.0, to: 0.6, step: 0.01}

transient:
  duration_s: 0.5
  initial_m: [0.0, 1.0e-6]
  sample_rate_hz: 20000
