<!-- Replica: rotary DC servo with an arm of radius r ending in a spherical
     read-head tip (paper Fig. 6). The body frame is the hinge; the arm lies
     along +y and the hinge axis is -x, so +theta moves the tip down toward the
     surface (spec section 2) and x_r = r * theta. The actuator input is the
     armature current in A; gear is the true torque constant K_t = K_f,r * r.
     Inertia J = M_r r^2, centre of mass, tip radius and contact settings are set
     from the scenario at build time (hapamp_sim/model.py). -->
<mujoco model="replica">
  <worldbody>
    <body name="arm" pos="0 -0.05 0.1">
      <joint name="theta" type="hinge" axis="-1 0 0"/>
      <inertial pos="0 0.025 0" mass="0.106" diaginertia="2e-4 2e-6 2e-4"/>
      <geom name="link" type="capsule" fromto="0 0 0 0 0.05 0" size="0.002" rgba="0.7 0.7 0.72 1"
            contype="0" conaffinity="0"/>
      <geom name="hub" type="cylinder" fromto="-0.006 0 0 0.006 0 0" size="0.008" rgba="0.2 0.2 0.2 1"
            contype="0" conaffinity="0"/>
      <geom name="tip" type="sphere" pos="0 0.05 0" size="0.0005" rgba="0.85 0.2 0.2 1"
            contype="0" conaffinity="0" condim="1"/>
      <site name="tip" pos="0 0.05 0" size="0.0002"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="motor" joint="theta" gear="0.4435" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
