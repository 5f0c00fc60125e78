# SBC against the surface wavelength, i.e. the texture frequency v / lambda at 5 mm/s (0.25 to 1.67 Hz).
# 3 mm is near the shortest wavelength the 0.5 mm tip can follow at A = 0.3 mm (2.43 mm).
# The duration covers the settle window plus two periods of the longest wavelength (20 mm: 4 s each).
name: surface_wavelength
description: "SBC: tracking and scales against the surface wavelength"
base: ../paper/sbc_surface1.yaml
set: {duration: 14}
grid:
  surface.wavelength: [3.0e-3, 5.0e-3, 7.5e-3, 10.0e-3, 15.0e-3, 20.0e-3]
cases:  # the position controller at the paper's two surfaces, for comparison
  - {controller.kind: position, controller.kp: 1210, controller.kd: 900, controller.replica_force_reference: 0.8,
     surface.wavelength: 10.0e-3}
  - {controller.kind: position, controller.kp: 1210, controller.kd: 900, controller.replica_force_reference: 0.8,
     surface.wavelength: 5.0e-3}
