# SBC position-loop gains K_p x K_d around the paper's 1500 / 1000 (section V), then the force gain C_f.
name: sbc_gains
description: "SBC: K_p x K_d grid, and C_f at the paper's K_p, K_d"
base: ../paper/sbc_surface1.yaml
set: {duration: 10}
grid:
  controller.kp: [500, 1000, 1500, 2500]
  controller.kd: [500, 1000, 1500]
cases:
  - {controller.cf: 0.5}
  - {controller.cf: 2}
  - {controller.cf: 4}
