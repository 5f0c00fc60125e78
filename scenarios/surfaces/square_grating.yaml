# A square grating the tip can ride: 0.1 mm edges (amplitude 50 um), 4 mm pitch, dragged at 2 mm/s (0.5 Hz):
# at 5 mm/s the tip leaves the surface for a step at the foot of each rising edge (contact_lost_fraction > 0),
# at 2 mm/s it stays on (measured: `hapamp run ... --set platform.velocity=5e-3`);
# corners rounded to 25 um (two arcs fit the 0.1 mm side); the edge stays below what the 0.5 mm tip rides (tip_radius - edge_radius).
name: square_grating
description: "Surface library: square grating"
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
  velocity: 2.0e-3
contact:
  model: analytic
  # mujoco route: the hfield resolves every feature by 8 samples (the edge radius 25 um / 8)
  hfield_resolution: 3.125e-6
surface:
  kind: grating
  shape: square
  amplitude: 50.0e-6
  wavelength: 4.0e-3
  duty: 0.5
  edge_radius: 25.0e-6
