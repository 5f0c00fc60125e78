# Cutoffs of the reaction force observer g_r and the disturbance observer g_d (Table I: both 300 rad/s)
# for the SBC on surface 1. With the stiff analytic contact, g_d of 400 rad/s and more makes the tip
# chatter on the surface (the platform then never starts), so g_d stays at or below Table I's value here.
name: observer_cutoff
description: "SBC: RFOB and DOB cutoff frequencies"
base: ../paper/sbc_surface1.yaml
set: {duration: 10}
grid:
  observer.rfob_cutoff: [100, 200, 300, 600, 1000]
  observer.dob_cutoff: [100, 200, 300]
