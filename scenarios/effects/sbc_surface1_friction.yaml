# Issue 29: the paper's SBC on surface 1 with tip friction (docs/friction.md). mu = 0.3: the order of a dry
# steel ball on a printed or machined polymer surface (0.2 to 0.4); the rig's own value is not measured.
# Coulomb only, so it runs on both routes (--set contact.model=mujoco).
name: sbc_surface1_friction
description: "Effects: sbc, surface 1, tip friction mu = 0.3"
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
surface:
  kind: sinusoid
  amplitude: 0.3e-3
  wavelength: 10.0e-3
platform:
  velocity: 5.0e-3
contact:
  model: analytic
  friction: 0.3
