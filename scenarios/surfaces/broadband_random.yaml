# Broadband self-affine roughness for the reproduction bandwidth (docs/felt-profile.md): Rq 3 um, Hurst 0.5
# (PSD ~ q^-2: more content at short wavelengths than fine_random), between 0.1 mm (50 Hz at 5 mm/s) and
# 10 mm (0.5 Hz), with the paper's SBC gains. Its slopes are gentle (the tip centre's locus and the closing
# differ by less than R |h'|, a few um), so |felt / envelope| measures the loop, not the tip's geometry.
name: broadband_random
description: "Surface library: broadband random roughness, 0.5-50 Hz at 5 mm/s"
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
  rms_height: 3.0e-6
  hurst: 0.5
  short_cutoff: 0.1e-3
  long_cutoff: 10.0e-3
  length: 0.2
  seed: 11
