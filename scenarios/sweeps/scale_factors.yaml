# SBC on surface 1 at every pairing of position scale s_x and force scale beta (Table I uses 3 and 3).
# 12 cases of 10 s: about 30 s on 1 core (hapamp batch scenarios/sweeps/scale_factors.yaml --out runs/scales).
name: scale_factors
description: "SBC: realised position and force scales against the intended ones"
base: ../paper/sbc_surface1.yaml
set: {duration: 10}
grid:
  controller.position_scale: [1, 2, 3, 5]
  controller.force_scale: [1, 3, 5]
