# "Fabricated surface 1": the paper's imperfections - surface 1 plus 5 um rms self-affine roughness
# (Hurst 0.8, 0.1-10 mm) and the 20 um bump of surface1_bump.yaml.
name: fabricated_surface1
description: "Surface library: surface 1 as fabricated (roughness and a bump)"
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
  # mujoco route: the hfield resolves every feature by 8 samples (the roughness's short cutoff 0.1 mm / 8)
  hfield_resolution: 12.5e-6
surface:
  kind: sinusoid
  amplitude: 0.3e-3
  wavelength: 10.0e-3
  roughness:
    rms_height: 5.0e-6
    hurst: 0.8
    short_cutoff: 0.1e-3
    long_cutoff: 10.0e-3
  defects:
    - {kind: bump, position: 25.0e-3, width: 2.0e-3, height: 20.0e-6}
