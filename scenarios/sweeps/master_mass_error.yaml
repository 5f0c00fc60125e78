# The master's true moving mass off its nominal M_nm = 0.643 kg (the observers and gamma keep the
# nominal one) from -30 % to +30 %, for the SBC and the position controller (paired gains: one axis).
name: master_mass_error
description: "SBC and position control with a master mass error of -30 % to +30 %"
base: ../paper/sbc_surface1.yaml
set: {duration: 10}
grid:
  master.mass: [0.450, 0.514, 0.579, 0.643, 0.707, 0.772, 0.836]
  controller:
    - {kind: sbc, kp: 1500, kd: 1000, replica_force_reference: null}
    - {kind: position, kp: 1210, kd: 900, replica_force_reference: 0.8}  # F_r^ref (the SBC has none)
