# Surface 1 with a 20 um raised-cosine bump, 2 mm wide, 25 mm along the travel (t ~ 5.7 s, inside the steady window).
name: surface1_bump
description: "Surface library: surface 1 with a 20 um bump"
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
  defects:
    - {kind: bump, position: 25.0e-3, width: 2.0e-3, height: 20.0e-6}
