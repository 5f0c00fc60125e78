# A measured-looking stylus trace (tools/make_measured_profile.py wrote measured_trace.csv): surface 1 as
# machined, with form error, roughness, a scratch and profilometer noise, sampled every 5 um.
name: measured_profile
description: "Surface library: a measured-looking profile"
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
  # mujoco route: the hfield resolves every feature by 8 samples (8 samples per feature: the file's 5 um spacing stands for a 64 x 5 um feature, / 8)
  hfield_resolution: 40.0e-6
surface:
  kind: profile
  file: measured_trace.csv
