<robot name="mesh_wheels">
  <link name="base"/>
  <link name="left_wheel"><collision><geometry><mesh filename="package://demo/meshes/wheel.stl"/></geometry></collision></link>
  <link name="right_wheel"><visual><geometry><mesh filename="package://demo/meshes/wheel.dae"/></geometry></visual></link>
  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="left_wheel"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.2 0.1"/><parent link="base"/><child link="right_wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
