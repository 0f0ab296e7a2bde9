<robot name="huge_numbers">
  <link name="base"/>
  <link name="left"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="1e308" length="0.02"/></geometry></collision></link>
  <link name="right"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision>
    <inertial><mass value="1e300"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="left_spin" type="continuous">
    <origin xyz="0 0.2 0.1"/><parent link="base"/><child link="left"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_spin" type="continuous">
    <origin xyz="0 -0.2 20000"/><parent link="base"/><child link="right"/><axis xyz="0 1 0"/>
  </joint>
</robot>
