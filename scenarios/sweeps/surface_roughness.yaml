# SBC on surface 1 with growing self-affine roughness (Hurst 0.8, 0.1-10 mm): how much of it reaches the hand.
name: surface_roughness
description: "SBC: surface 1 with roughness of growing rms height"
base: ../surfaces/surface1.yaml
set: {duration: 14}
grid:
  surface.roughness.rms_height: [0.0, 1.0e-6, 2.0e-6, 5.0e-6, 10.0e-6]
