# The paper's surface 1: 0.6 mm peak-to-peak, wavelength 10 mm (0.5 Hz at 5 mm/s), under the paper's SBC.
name: surface1
description: "Surface library: paper surface 1"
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
  kind: sinusoid
  amplitude: 0.3e-3
  wavelength: 10.0e-3
