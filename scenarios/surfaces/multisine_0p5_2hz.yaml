# Two components felt at 0.5 Hz and 2 Hz at 5 mm/s: wavelengths 10 mm and 2.5 mm. The tip (0.5 mm) follows
# both troughs: tip_radius * sum A k^2 = 0.5e-3 * (0.3e-3 * 395 + 0.1e-3 * 6317) = 0.37 < 1.
name: multisine_0p5_2hz
description: "Surface library: multisine 0.5 + 2 Hz"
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
surface:
  kind: multisine
  components:
    - {amplitude: 0.3e-3, wavelength: 10.0e-3}
    - {amplitude: 0.1e-3, wavelength: 2.5e-3}
