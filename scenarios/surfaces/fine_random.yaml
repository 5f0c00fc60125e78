# Fine self-affine random roughness: Rq 2 um, Hurst 0.8, between 0.1 mm and 10 mm, 0.2 m long (repeats).
name: fine_random
description: "Surface library: fine random roughness"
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
platform:
  velocity: 5.0e-3
contact:
  model: analytic
  # mujoco route: the hfield resolves every feature by 8 samples (the short cutoff 0.1 mm / 8)
  hfield_resolution: 12.5e-6
surface:
  kind: random
  rms_height: 2.0e-6
  hurst: 0.8
  short_cutoff: 0.1e-3
  long_cutoff: 10.0e-3
  length: 0.2
  seed: 7
