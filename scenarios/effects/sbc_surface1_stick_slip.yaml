# Issue 29: the paper's SBC on surface 1 with a tip that can stick and slip (docs/friction.md): friction on a
# Stribeck curve (mu_k = 0.3, mu_s = 0.4, v_S = 5 mm/s: the drag speed sits on its falling slope) and the arm's
# bending along the travel (3 E I / r^3 = 1.7e5 N/m for a 5 mm x 10 mm aluminium arm 50 mm long; 2 % of critical
# damping, 2 zeta sqrt(k m) = 5.4 N s/m with the arm's mass at the tip). Analytic route only.
name: sbc_surface1_stick_slip
description: "Effects: sbc, surface 1, tip friction on a Stribeck curve and the arm bending along the travel"
duration: 20.0
timestep: 35.0e-6
control_period: 35.0e-6
seed: 1
controller:
  kind: sbc
  position_scale: 3.0
  force_scale: 3.0
  kp: 1500.0
  kd: 1000.0
  cf: 1.0
observer:
  dob_cutoff: 300.0
  rfob_cutoff: 300.0
  velocity_cutoff: 250.0
master:
  mass: 0.643
  nominal_mass: 0.643
  nominal_force_constant: 24.0
replica:
  mass: 0.106
  nominal_mass: 0.106
  nominal_force_constant: 8.87
  arm_radius: 0.05
  lateral_stiffness: 1.7e5
  lateral_damping: 5.4
surface:
  kind: sinusoid
  amplitude: 0.3e-3
  wavelength: 10.0e-3
platform:
  velocity: 5.0e-3
contact:
  model: analytic
  friction: 0.3
  friction_static: 0.4
  stribeck_velocity: 5.0e-3
