# The surface library (scenarios/surfaces/) under the paper's SBC, one case per surface, 14 s each.
# Each case gives the whole surface section's keys it needs; keys of other kinds stay at their values
# from the base and are unused (a case that switches surface.kind inherits them: not refused as keys
# of another kind, docs/surfaces.md).
name: surface_library
description: "SBC over the surface library"
base: ../surfaces/surface1.yaml
set: {duration: 14}
cases:
  - {surface.kind: sinusoid, surface.wavelength: 10.0e-3}
  - {surface.kind: sinusoid, surface.wavelength: 5.0e-3}
  - {surface.kind: multisine, surface.components: [{amplitude: 0.3e-3, wavelength: 10.0e-3}, {amplitude: 0.1e-3, wavelength: 2.5e-3}]}
  - {surface.kind: grating, surface.shape: square, surface.amplitude: 50.0e-6, surface.wavelength: 4.0e-3, surface.edge_radius: 25.0e-6, platform.velocity: 2.0e-3}
  - {surface.kind: random, surface.rms_height: 2.0e-6, surface.hurst: 0.8, surface.short_cutoff: 0.1e-3, surface.long_cutoff: 10.0e-3, surface.seed: 7}
  - {surface.kind: sinusoid, surface.roughness.rms_height: 5.0e-6, surface.defects: [{kind: bump, position: 40.0e-3, width: 2.0e-3, height: 20.0e-6}]}
