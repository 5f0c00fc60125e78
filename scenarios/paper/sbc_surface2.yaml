# Paper reproduction: acceleration-based scaling bilateral control with mass normalisation, eqs. (8)-(17), Fig. 11.
# Table I values and the section V gains; surface 2 (0.6 mm peak-to-peak, wavelength 5.0e-3 m,
# 1.0 Hz at 5 mm/s). Every key not given takes the default documented in scenarios/README.md.
name: sbc_surface2
description: "Paper section V: sbc controller, surface 2"
duration: 20.0
timestep: 35.0e-6
control_period: 35.0e-6
seed: 1
controller:
  kind: sbc
  position_scale: 3.0      # alpha (position) or alpha/gamma (sbc) = 3, Table I
  force_scale: 3.0         # beta = 3, Table I
  kp: 1500.0
  kd: 1000.0
  cf: 1.0
observer:
  dob_cutoff: 300.0        # g_d, Table I
  rfob_cutoff: 300.0       # g_r, Table I
  velocity_cutoff: 250.0   # g_pd, Table I
master:
  mass: 0.643
  nominal_mass: 0.643      # M_nm, Table I
  nominal_force_constant: 24.0   # K_fn,m, Table I
replica:
  mass: 0.106
  nominal_mass: 0.106      # M_nr, Table I
  nominal_force_constant: 8.87   # K_fn,r, Table I
  arm_radius: 0.05         # assumed: the paper does not give it
surface:
  kind: sinusoid
  amplitude: 0.3e-3
  wavelength: 5.0e-3
platform:
  velocity: 5.0e-3         # assumed: the paper does not give it
contact:
  model: analytic
