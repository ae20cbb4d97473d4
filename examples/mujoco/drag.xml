<!-- A rod (2.54 cm x 10 cm, axis along y; grft's cylinder primitive, rod.stl) dragged along +x
     at 12.5 PD (4 cm) below the free surface z = 0 by a velocity servo; grft supplies the
     granular force (grft_mujoco_drag). No MuJoCo contacts: the medium is grft's. -->
<mujoco model="grft rod drag">
  <option timestep="2e-4"/>
  <asset>
    <mesh name="rod" file="rod.stl"/>
  </asset>
  <worldbody>
    <body name="intruder" pos="0 0 -0.04">
      <joint name="x" type="slide" axis="1 0 0"/>
      <geom name="rod" type="mesh" mesh="rod" density="8000" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="drive" joint="x" kv="2000"/>
  </actuator>
</mujoco>
