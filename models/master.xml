<!-- Master: linear motor under the operator's hand (paper Fig. 8).
     One slide joint along +x, the direction the operator pushes (spec section 2).
     The actuator input is the armature current in A; gear is the true force
     constant K_f,m in N/A. Mass, gear, friction, current limit and amplifier lag
     are set from the scenario at build time (hapamp_sim/model.py). -->
<mujoco model="master">
  <worldbody>
    <body name="carriage" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="0.643" diaginertia="1e-4 1e-4 1e-4"/>
      <geom name="carriage" type="box" size="0.03 0.02 0.008" rgba="0.25 0.45 0.8 1" contype="0" conaffinity="0"/>
      <geom name="palm_rest" type="box" pos="-0.03 0 0.02" size="0.006 0.025 0.015" rgba="0.9 0.75 0.6 1"
            contype="0" conaffinity="0"/>
      <site name="handle" pos="-0.036 0 0.02" size="0.003"/>
    </body>
    <geom name="stator" type="box" pos="0 0 -0.012" size="0.12 0.015 0.004" rgba="0.3 0.3 0.3 1"
          contype="0" conaffinity="0"/>
  </worldbody>
  <actuator>
    <motor name="motor" joint="x" gear="24" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
