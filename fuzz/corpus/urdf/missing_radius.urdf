<robot name="missing_radius">
  <link name="base"/>
  <link name="wheel">
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder length="0.02"/></geometry></collision>
    <visual><geometry/></visual>
    <inertial><origin xyz="0 0 0"/><inertia ixx="1" iyy="1" izz="1"/></inertial>
  </link>
  <joint name="spin" type="continuous">
    <origin xyz="0 0 0.1"/><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/>
  </joint>
</robot>
