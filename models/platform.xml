<!-- Surface platform: a linear stage dragged along +x at constant velocity by a
     stiff position servo (reference x = v (t - t_start)), carrying the surface.
     The surface is a height field whose samples, extent and placement are
     generated from the scenario's profile at build time (hapamp_sim/model.py);
     the placeholder below is replaced. With contact.model analytic the hfield is
     only rendered (contype/conaffinity 0). -->
<mujoco model="platform">
  <asset>
    <hfield name="surface" nrow="2" ncol="2" size="0.05 0.01 0.0006 0.002"/>
  </asset>
  <worldbody>
    <body name="stage" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="2.0" diaginertia="1e-2 1e-2 1e-2"/>
      <geom name="table" type="box" pos="0 0 0.02" size="0.15 0.03 0.01" rgba="0.55 0.5 0.45 1"
            contype="0" conaffinity="0"/>
      <geom name="surface" type="hfield" hfield="surface" rgba="0.35 0.6 0.35 1"
            contype="0" conaffinity="0" condim="1"/>
    </body>
  </worldbody>
  <actuator>
    <general name="drive" joint="x" gaintype="fixed" gainprm="2e5" biastype="affine" biasprm="0 -2e5 -1300"/>
  </actuator>
</mujoco>
