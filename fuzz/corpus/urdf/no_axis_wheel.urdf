<robot name="no_axis_wheel">
  <!-- The wheels' cylinders run along y (rpy roll 90°), but the joints have no <axis>:
       they turn about x, the URDF default, so the disks would roll sideways. -->
  <link name="base"/>
  <link name="left"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <link name="right"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision></link>
  <joint name="left_spin" type="continuous">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="left"/>
  </joint>
  <joint name="right_spin" type="continuous">
    <origin xyz="0 -0.2 0.1"/><parent link="base"/><child link="right"/>
  </joint>
</robot>
